#include "cli/commands.hpp"

int main(int argc, char** argv) { return adit::mainEntry(argc, argv); }
