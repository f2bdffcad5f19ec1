#include "cli.hpp"
namespace clumpkit::cli {
void add_fit_command(CLI::App&, Status&) {}
}
