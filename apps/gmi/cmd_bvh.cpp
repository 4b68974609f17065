// gmi info, gmi convert (placeholder while the commands are written).
#include "commands.hpp"

namespace gmi::cli {
void register_info_convert(CLI::App&) {}
}  // namespace gmi::cli
