#pragma once
// A run's verdict (DESIGN.md section 3): "pass" every expectation held, "fail" a run
// completed and an expectation failed, "error" the run could not be judged (a blow-up, an
// error in the scenario's own code).
#include <optional>
#include <ostream>
#include <string_view>

namespace adit {

enum class Verdict { Pass, Fail, Error };

const char* verdictName(Verdict v);
std::optional<Verdict> verdictFromName(std::string_view name);
inline std::ostream& operator<<(std::ostream& os, Verdict v) { return os << verdictName(v); }

}  // namespace adit
