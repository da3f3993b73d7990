#pragma once
// fsi-rigid's program: validation, the coupled participant or the standalone marker listing.
namespace fsi::rigid {

int main(int argc, char** argv);

}  // namespace fsi::rigid
