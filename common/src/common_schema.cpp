// Schema of the scene sections shared by every program: [run], [[participant]], [output],
// [checkpoint]. Coupling settings live in the coupler's schema, physics in each participant's.
#include "fsi/config.hpp"

namespace fsi::config {

const Schema& common_schema() {
  static const Schema schema = {
      {"run",
       "What the run is and how long it lasts.",
       {
           {"name", Type::String, "\"run\"", "", "Scene name (used in metrics.json and logs)."},
           {"end_time", Type::Real, "1.0", "s", "Simulated end time.", 0.0, {}, {}, true},
           {"launch", Type::String, "\"mpmd\"", "", "How ./fsi run starts the programs.", {}, {},
            {"mpmd", "separate"}},
           {"peer_timeout", Type::Real, "10.0", "s",
            "A peer silent for this long (no message, no heartbeat) is declared dead.", 0.1, 3600.0},
           {"register_timeout", Type::Real, "60.0", "s",
            "How long the coupler waits for all participants to say Hello.", 0.1, 3600.0},
       }},
      {"participant",
       "One entry per participant program ([[participant]]). Its own settings are in the section "
       "named after it.",
       {
           {"name", Type::String, "", "", "Participant name; also the name of its settings section."},
           {"program", Type::String, "", "", "Executable (name in the build's bin/ or a path)."},
           {"ranks", Type::Int, "1", "", "MPI ranks of this participant.", 1.0, 4096.0},
           {"role", Type::String, "\"solid\"", "", "Which side of the interface it is.", {}, {},
            {"fluid", "solid"}},
           {"sends", Type::StringList, "[]", "",
            "Interface fields it sends each window, as \"name:components\" (e.g. [\"force:3\"])."},
           {"sections", Type::StringList, "[]", "",
            "Further top-level sections its program reads and validates (besides the one named after it)."},
       },
       true},
      {"output",
       "What a run writes to its output directory.",
       {
           {"history", Type::Bool, "true", "", "Write history.csv (one row per coupling window or step)."},
           {"progress_interval", Type::Real, "2.0", "s", "Wall time between progress lines (0 = every window).",
            0.0},
           {"fields_every", Type::Int, "0", "", "Write fields every N windows/steps (0 = only at the end).", 0.0},
       }},
      {"checkpoint",
       "Checkpoints: every participant writes its state for the same window, plus the coupler's.",
       {
           {"every", Type::Int, "0", "", "Checkpoint every N windows (0 = never, except on a clean stop).", 0.0},
           {"on_stop", Type::Bool, "true", "", "Write a checkpoint at the end of the run."},
           {"keep", Type::Int, "2", "", "How many complete checkpoints to keep.", 1.0},
       }},
  };
  return schema;
}

}  // namespace fsi::config
