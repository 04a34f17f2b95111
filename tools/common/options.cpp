#include "options.h"

#include "tool.h"

#include "pcl_haptic/io/json_output.h"
#include "pcl_haptic/io/pcd_stream.h"

#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>

namespace pcl_haptic {
namespace tools {

std::string readable(double value) {
  std::ostringstream os;
  os << value;
  return os.str();
}

namespace {

/// The number in `input`, or the reason it is not a finite one.
std::string parseFinite(const std::string& input, double& value) {
  if (!CLI::detail::lexical_cast(input, value)) return "'" + input + "' is not a number";
  if (!std::isfinite(value)) return "'" + input + "' is not a finite number";
  return {};
}

std::string intervalText(double lo, Bound lo_bound, double hi, Bound hi_bound) {
  const bool no_lo = lo == -std::numeric_limits<double>::infinity();
  const bool no_hi = hi == std::numeric_limits<double>::infinity();
  const bool lo_open = lo_bound == Bound::open, hi_open = hi_bound == Bound::open;
  if (no_lo && no_hi) return "finite";
  if (no_hi) return (lo_open ? "> " : ">= ") + readable(lo);
  if (no_lo) return (hi_open ? "< " : "<= ") + readable(hi);
  return (lo_open ? "(" : "[") + readable(lo) + ", " + readable(hi) + (hi_open ? ")" : "]");
}

}  // namespace

CLI::Validator inInterval(double lo, Bound lo_bound, double hi, Bound hi_bound) {
  const std::string text = intervalText(lo, lo_bound, hi, hi_bound);
  return CLI::Validator(
      [=](std::string& input) -> std::string {
        double value = 0;
        const std::string why = parseFinite(input, value);
        if (!why.empty()) return why;
        const bool below = lo_bound == Bound::open ? !(value > lo) : !(value >= lo);
        const bool above = hi_bound == Bound::open ? !(value < hi) : !(value <= hi);
        if (below || above) return "'" + input + "' is not " + (text[0] == '[' || text[0] == '(' ? "in " : "") + text;
        return {};
      },
      text);
}

CLI::Validator finiteNumber() {
  const double inf = std::numeric_limits<double>::infinity();
  return inInterval(-inf, Bound::open, inf, Bound::open);
}

CLI::Validator atLeast(double lo, Bound bound) {
  return inInterval(lo, bound, std::numeric_limits<double>::infinity(), Bound::open);
}

CLI::Validator atMost(double hi, Bound bound) {
  return inInterval(-std::numeric_limits<double>::infinity(), Bound::open, hi, bound);
}

CLI::Validator positive() { return atLeast(0, Bound::open); }
CLI::Validator nonNegative() { return atLeast(0, Bound::closed); }
CLI::Validator positiveLength() { return inInterval(0, Bound::open, kMaxLength, Bound::closed); }
CLI::Validator nonNegativeLength() { return inInterval(0, Bound::closed, kMaxLength, Bound::closed); }
CLI::Validator coordinate() { return inInterval(-kMaxLength, Bound::closed, kMaxLength, Bound::closed); }

CLI::Validator fraction() { return inInterval(0, Bound::closed, 1, Bound::closed); }

CLI::Validator countInRange(long long lo, long long hi) {
  const std::string text = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [=](std::string& input) -> std::string {
        long long value = 0;
        if (!CLI::detail::lexical_cast(input, value)) return "'" + input + "' is not an integer in " + text;
        if (value < lo || value > hi) return "'" + input + "' is not in " + text;
        return {};
      },
      text);
}

namespace {

template <typename T>
std::string joined(const std::vector<T>& values) {
  std::string out;
  for (const T& v : values) out += (out.empty() ? "" : ",") + readable(static_cast<double>(v));
  return out;
}

template <typename T>
CLI::Option* addVector(CLI::App& app, const std::string& name, std::vector<T>& values, std::size_t count,
                       const std::string& description, const CLI::Validator& each) {
  // One word, split here: CLI11's delimiter + expected(N) counts words, so "--center 0,0,0.5 out.pcd" took
  // out.pcd as a fourth value.
  auto* option = app.add_option_function<std::string>(
      name,
      [&values, count, each, name](const std::string& word) {
        std::vector<std::string> parts = CLI::detail::split(word, ',');
        if (parts.size() != count)
          throw CLI::ValidationError(name, "needs " + std::to_string(count) + " comma-separated values, got '" +
                                               word + "'");
        std::vector<T> parsed;
        for (std::string& part : parts) {
          const std::string why = each(part);
          if (!why.empty()) throw CLI::ValidationError(name, why);
          T value{};
          if (!CLI::detail::lexical_cast(part, value))
            throw CLI::ValidationError(name, "'" + part + "' is not a number");
          parsed.push_back(value);
        }
        values = parsed;
      },
      description);
  std::string type = "V1";
  for (std::size_t i = 1; i < count; ++i) type += ",V" + std::to_string(i + 1);
  option->type_name(type + (each.get_description().empty() ? "" : " each " + each.get_description()));
  if (!values.empty()) option->default_str(joined(values));
  return option;
}

}  // namespace

CLI::Option* addVectorOption(CLI::App& app, const std::string& name, std::vector<double>& values, std::size_t count,
                             const std::string& description, const CLI::Validator& each) {
  return addVector(app, name, values, count, description, each);
}

CLI::Option* addVectorOption(CLI::App& app, const std::string& name, std::vector<int>& values, std::size_t count,
                             const std::string& description, const CLI::Validator& each) {
  return addVector(app, name, values, count, description, each);
}

JsonResult::JsonResult(CLI::App& app, const std::string& names) {
  app.add_option(names, path_,
                 "Write the JSON result to this file instead of stdout (needed for a JSON result when a cloud goes "
                 "to stdout)")
      ->check(kOutputFileOrStdout);
}

void JsonResult::add(io::OutputFiles& outputs) {
  id_ = outputs.add("--json", !path_.empty() ? path_ : outputs.anyToStdout() ? "" : "-");
}

void JsonResult::write(io::OutputFiles& outputs, const nlohmann::json& result) const {
  outputs.write(id_, [&](std::ostream& os) { io::writeJson(result, os); });
}

nlohmann::json makeResult(const Tool& tool, const std::string& input) { return io::makeResult(tool.name(), input); }

nlohmann::json makeGeneratedResult(const Tool& tool) {
  nlohmann::json result = io::makeResult(tool.name(), "");
  result["input"] = nullptr;
  return result;
}

}  // namespace tools
}  // namespace pcl_haptic
