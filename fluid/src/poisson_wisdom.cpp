// Saving and loading FFTW wisdom so a restarted run plans the same transforms.
#include <fftw3.h>

#include "fluid/poisson.hpp"
#include "fsi/error.hpp"

namespace fsi::fluid {

bool load_fftw_wisdom(const std::string& path) {
  return fftw_import_wisdom_from_filename(path.c_str()) != 0;
}

void save_fftw_wisdom(const std::string& path) {
  if (fftw_export_wisdom_to_filename(path.c_str()) == 0)
    throw UserError("fluid Poisson: cannot write FFTW wisdom to '" + path +
                    "'; check that the directory exists and is writable");
}

}  // namespace fsi::fluid
