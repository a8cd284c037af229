// dmvr::Error: the one exception type for bad input (files, scenes, command lines).
// The message names what and where ("neghip.nhdr: sizes 66x66x66 need 287496 bytes, the data
// file has 1000"); the program prints it once and exits non-zero before writing any output.
#pragma once

#include <stdexcept>
#include <string>

namespace dmvr {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace dmvr
