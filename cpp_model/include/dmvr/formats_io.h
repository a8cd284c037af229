// Loading and checking fixed-point configurations (hdl/configs/NAME.json):
//   {"description": "...", "formats": {"dim_bits": 10, ...}}  every width present, no others.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "dmvr/formats.h"

namespace dmvr {

// The rules between widths (docs/interfaces.md §7); a dmvr::Error naming `where` and the rule.
void validate_formats(const Formats& f, const std::string& where);

// Parses and validates a configuration file; errors name the file and the key.
Formats load_formats(const std::filesystem::path& file);

// The names of the configurations in DMVR_CONFIG_DIR (hdl/configs by default), sorted.
std::vector<std::string> config_names();

// DMVR_CONFIG_DIR/NAME.json; an error lists the configurations there. A name ending in .json
// is a file name, taken as it is (an error if it does not exist).
std::filesystem::path config_file(const std::string& name);

}  // namespace dmvr
