#include "cli.hpp"
namespace clumpkit::cli {
void add_info_command(CLI::App&, Status&) {}
}
