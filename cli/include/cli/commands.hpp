#pragma once
// The `adit` command line (DESIGN.md section 3). Each returns the process exit code:
// 0 every expectation held, 1 an expectation failed, 2 bad input, 3 internal error.
#include <string>
#include <vector>

namespace adit {

int runCommand(const std::vector<std::string>& args);
int checkCommand(const std::vector<std::string>& args);
int mainEntry(int argc, char** argv);

}  // namespace adit
