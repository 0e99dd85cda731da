#pragma once
// `adit matrix`: every combination of each scenario's matrix axes (minus its exclusions),
// run in parallel worker processes, with a table as they finish and JUnit XML.
#include <map>
#include <string>
#include <vector>

#include "scripting/scenario_def.hpp"

namespace adit {

using Combination = std::map<std::string, std::string>;  // axis -> value

// The cartesian product of the axes, in axis-name order, minus every combination that
// matches all pairs of an exclude entry. A scenario without a matrix has one, empty, combination.
std::vector<Combination> expandMatrix(const ScenarioDef& def);

// "wind=2.3,fan=on" (axis-name order); "" for the empty combination.
std::string combinationLabel(const Combination& c);

int matrixCommand(const std::vector<std::string>& args);

}  // namespace adit
