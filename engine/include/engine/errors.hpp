#pragma once
// InputError (bad input: exit code 2) lives in the interface, so the onboard Defs' validate()
// throws the same type.
#include "autonomy/def_check.hpp"
