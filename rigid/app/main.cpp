// fsi-rigid SCENE --out DIR [--set key=value]... [--name NAME] [--check]
// A rigid body with prescribed motion from the scene's solid section (the shapes of fsi-solid);
// coupled, it stands in for fsi-solid. Alone, it writes its surface markers to DIR/markers.csv.
#include "fsi/rigid/run.hpp"

int main(int argc, char** argv) { return fsi::rigid::main(argc, argv); }
