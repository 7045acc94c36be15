#include "sar_slam/core/common/params.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <regex>
#include <set>
#include <sstream>

namespace sar_slam::core {
namespace {

// ---- formatting ----------------------------------------------------------------------------

// The shortest text that reads back as the same double (std::to_chars without a precision).
std::string ShortestDouble(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

// A bound in interval notation: 10, 0.05, inf.
std::string FormatBound(double value) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return ShortestDouble(value);
}

// A double as YAML writes it, always recognisable as a double: 5.0 rather than 5, .inf, .nan.
std::string FormatDouble(double value) {
  if (std::isnan(value)) return ".nan";
  if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
  std::string text = ShortestDouble(value);
  if (text.find_first_of(".e") == std::string::npos) {
    text += ".0";
  } else if (text.find('e') != std::string::npos && text.find('.') == std::string::npos) {
    // YAML 1.1 needs a '.' and a signed exponent to read a double: 1e-07 becomes 1.0e-07.
    text.insert(text.find('e'), ".0");
    const std::size_t sign = text.find('e') + 1;
    if (text[sign] != '-' && text[sign] != '+') text.insert(sign, "+");
  }
  return text;
}

std::string Quote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) {
    quoted += c;
    if (c == '\'') quoted += '\'';  // YAML single-quoted style doubles a quote
  }
  return quoted + "'";
}

const char* WithArticle(ParamType type) {
  switch (type) {
    case ParamType::kBool: return "a bool";
    case ParamType::kInt: return "an int";
    case ParamType::kDouble: return "a double";
    case ParamType::kString: return "a string";
    case ParamType::kDoubleList: return "a list of doubles";
  }
  return "a value";
}

std::string DocSuffix(const OptionInfo& info) { return info.doc.empty() ? "" : ": " + info.doc; }

std::string JoinQuoted(const std::vector<std::string>& items) {
  std::string text;
  for (const std::string& item : items) text += (text.empty() ? "" : ", ") + Quote(item);
  return text;
}

std::vector<std::string> SplitKey(const std::string& key) {
  std::vector<std::string> segments;
  std::size_t start = 0;
  while (true) {
    const std::size_t slash = key.find('/', start);
    segments.push_back(key.substr(start, slash - start));
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return segments;
}

bool IsUnder(const std::string& key, const std::string& prefix) {
  if (prefix.empty()) return true;
  return key == prefix || (key.size() > prefix.size() && key.compare(0, prefix.size(), prefix) == 0 &&
                           key[prefix.size()] == '/');
}

// ---- close-match suggestions ---------------------------------------------------------------

// Optimal string alignment distance: insertions, deletions, substitutions and transpositions of
// adjacent characters each cost 1 (a swapped pair, the commonest typo, is one edit).
std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[a.size()][b.size()];
}

// The candidate closest to `word`, if close enough to be a likely typo: at most a third of the
// word's length in edits (1 to 3). Ties go to the earlier candidate.
std::optional<std::string> ClosestMatch(const std::string& word, const std::vector<std::string>& candidates) {
  const std::size_t limit = std::clamp<std::size_t>(word.size() / 3, 1, 3);
  std::optional<std::string> best;
  std::size_t best_distance = limit + 1;
  for (const std::string& candidate : candidates) {
    const std::size_t distance = EditDistance(word, candidate);
    if (distance < best_distance) {
      best_distance = distance;
      best = candidate;
    }
  }
  return best;
}

// ---- YAML ----------------------------------------------------------------------------------

std::string Where(const std::string& source, const YAML::Mark& mark) {
  if (mark.is_null()) return source + ": ";
  return source + ":" + std::to_string(mark.line + 1) + ": ";
}

// The digits of a YAML 1.1 integer or float without its '_' separators and leading '+'.
std::string StripNumber(const std::string& text) {
  std::string digits;
  for (char c : text) {
    if (c != '_') digits += c;
  }
  if (!digits.empty() && digits[0] == '+') digits.erase(0, 1);
  return digits;
}

// An integer in base `base` after `prefix_length` characters ("0x", "0b"); nullopt when it does
// not fit in 64 bits.
std::optional<std::int64_t> ParseYamlInt(const std::string& text, int base, std::size_t prefix_length) {
  std::string digits = StripNumber(text);
  const bool negative = !digits.empty() && digits[0] == '-';
  digits.erase(0, (negative ? 1 : 0) + prefix_length);
  std::uint64_t magnitude = 0;
  const char* end = digits.data() + digits.size();
  const auto result = std::from_chars(digits.data(), end, magnitude, base);
  const auto max = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  if (result.ec != std::errc() || result.ptr != end || magnitude > max + (negative ? 1 : 0)) return std::nullopt;
  if (!negative) return static_cast<std::int64_t>(magnitude);
  return magnitude == max + 1 ? std::numeric_limits<std::int64_t>::min() : -static_cast<std::int64_t>(magnitude);
}

// The typed value of a plain (unquoted) YAML scalar under PyYAML's YAML 1.1 resolver, the one
// rosparam and roslaunch use, so a file means the same to both. Sets *problem for a number that
// does not fit in an int64 or a double.
ParamValue ResolvePlainScalar(const std::string& text, std::string* problem) {
  static const std::set<std::string> kTrue = {"yes", "Yes", "YES", "true", "True", "TRUE", "on", "On", "ON"};
  static const std::set<std::string> kFalse = {"no", "No", "NO", "false", "False", "FALSE", "off", "Off", "OFF"};
  if (kTrue.count(text) != 0) return true;
  if (kFalse.count(text) != 0) return false;

  struct IntForm {
    std::regex pattern;
    int base;
    std::size_t prefix_length;
  };
  static const IntForm kIntForms[] = {
      {std::regex("[-+]?0b[01_]*[01][01_]*"), 2, 2},
      {std::regex("[-+]?0x[0-9a-fA-F_]*[0-9a-fA-F][0-9a-fA-F_]*"), 16, 2},
      {std::regex("[-+]?0[0-7_]+"), 8, 0},  // YAML 1.1: a leading 0 means octal (017 is 15)
      {std::regex("[-+]?(0|[1-9][0-9_]*)"), 10, 0},
  };
  for (const IntForm& form : kIntForms) {
    if (!std::regex_match(text, form.pattern)) continue;
    if (std::optional<std::int64_t> value = ParseYamlInt(text, form.base, form.prefix_length)) return *value;
    *problem = "the integer " + text + " does not fit in 64 bits";
    return text;
  }

  static const std::regex kFloat("[-+]?[0-9][0-9_]*\\.[0-9_]*([eE][-+][0-9]+)?|\\.[0-9_]*[0-9][0-9_]*([eE][-+][0-9]+)?");
  static const std::regex kInf("[-+]?\\.(inf|Inf|INF)");
  static const std::regex kNan("\\.(nan|NaN|NAN)");
  if (std::regex_match(text, kInf)) {
    return text[0] == '-' ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  }
  if (std::regex_match(text, kNan)) return std::numeric_limits<double>::quiet_NaN();
  if (std::regex_match(text, kFloat)) {
    const std::string digits = StripNumber(text);
    double value = 0.0;
    const char* end = digits.data() + digits.size();
    const auto result = std::from_chars(digits.data(), end, value);
    if (result.ec == std::errc() && result.ptr == end) return value;
    *problem = "the number " + text + " is outside the range of a double";
    return text;
  }
  return text;
}

bool IsPlain(const YAML::Node& node) { return node.Tag() == "?"; }
bool IsStringTag(const YAML::Node& node) { return node.Tag() == "!" || node.Tag() == "tag:yaml.org,2002:str"; }

bool ValidKey(const std::string& key) {
  for (const std::string& segment : SplitKey(key)) {
    if (segment.empty()) return false;
  }
  return true;
}

class YamlFlattener {
 public:
  YamlFlattener(std::string source, ParamMap* params, Status* status)
      : source_(std::move(source)), params_(params), status_(status) {}

  void Map(const YAML::Node& map, const std::string& prefix) {
    for (const auto& entry : map) {
      const YAML::Node key_node = entry.first;  // copies: a Node is a handle
      if (!key_node.IsScalar()) {
        status_->Add(Where(source_, key_node.Mark()) + "a key under " +
                     (prefix.empty() ? std::string("the top level") : Quote(prefix)) + " is not a plain name");
        continue;
      }
      const std::string key = JoinKey(prefix, key_node.Scalar());
      if (!ValidKey(key)) {
        status_->Add(Where(source_, key_node.Mark()) + "key " + Quote(key) + " has an empty name part");
        continue;
      }
      Value(entry.second, key, key_node.Mark());
    }
  }

 private:
  void Value(const YAML::Node& node, const std::string& key, const YAML::Mark& key_mark) {
    const std::string where = Where(source_, key_mark);
    switch (node.Type()) {
      case YAML::NodeType::Map:
        Map(node, key);
        return;
      case YAML::NodeType::Sequence:
        List(node, key, where);
        return;
      case YAML::NodeType::Scalar: {
        std::string problem;
        ParamValue value = Scalar(node, &problem);
        if (!problem.empty()) {
          status_->Add(where + "parameter " + Quote(key) + ": " + problem);
          return;
        }
        Store(key, std::move(value), where);
        return;
      }
      case YAML::NodeType::Null:
      case YAML::NodeType::Undefined:
        status_->Add(where + "parameter " + Quote(key) + " has no value");
        return;
    }
  }

  ParamValue Scalar(const YAML::Node& node, std::string* problem) const {
    if (IsStringTag(node)) return node.Scalar();
    if (IsPlain(node)) return ResolvePlainScalar(node.Scalar(), problem);
    *problem = "the YAML tag '" + node.Tag() + "' is not supported; write the value without a tag";
    return node.Scalar();
  }

  void List(const YAML::Node& sequence, const std::string& key, const std::string& where) {
    ParamList list;
    for (std::size_t i = 0; i < sequence.size(); ++i) {
      const YAML::Node element = sequence[i];
      const std::string element_problem =
          where + "parameter " + Quote(key) + " must be a list of numbers; element " + std::to_string(i) + " is ";
      if (!element.IsScalar()) {
        status_->Add(element_problem + "not a number");
        return;
      }
      std::string problem;
      const ParamValue value = Scalar(element, &problem);
      if (!problem.empty()) {
        status_->Add(element_problem + problem);
        return;
      }
      if (const std::int64_t* i_value = std::get_if<std::int64_t>(&value)) {
        list.push_back(static_cast<double>(*i_value));
      } else if (const double* d_value = std::get_if<double>(&value)) {
        list.push_back(*d_value);
      } else {
        status_->Add(element_problem + TypeName(TypeOf(value)) + " " + FormatValue(value));
        return;
      }
    }
    Store(key, std::move(list), where);
  }

  void Store(const std::string& key, ParamValue value, const std::string& where) {
    if (params_->Contains(key)) {
      status_->Add(where + "parameter " + Quote(key) + " is given twice");
      return;
    }
    params_->Set(key, std::move(value));
  }

  std::string source_;
  ParamMap* params_;
  Status* status_;
};

// The YAML 1.2 reading of a string that YAML 1.1 took as text, for a hint in the type error.
bool LooksLikeNumber(const std::string& text) {
  static const std::regex kNumber("[-+]?([0-9]+\\.?[0-9]*|\\.[0-9]+)([eE][-+]?[0-9]+)?");
  return std::regex_match(text, kNumber);
}

}  // namespace

// ---- values --------------------------------------------------------------------------------

ParamType TypeOf(const ParamValue& value) {
  switch (value.index()) {
    case 0: return ParamType::kBool;
    case 1: return ParamType::kInt;
    case 2: return ParamType::kDouble;
    case 3: return ParamType::kString;
    default: return ParamType::kDoubleList;
  }
}

const char* TypeName(ParamType type) {
  switch (type) {
    case ParamType::kBool: return "bool";
    case ParamType::kInt: return "int";
    case ParamType::kDouble: return "double";
    case ParamType::kString: return "string";
    case ParamType::kDoubleList: return "list of doubles";
  }
  return "value";
}

std::string FormatValue(const ParamValue& value) {
  if (const bool* b = std::get_if<bool>(&value)) return *b ? "true" : "false";
  if (const std::int64_t* i = std::get_if<std::int64_t>(&value)) return std::to_string(*i);
  if (const double* d = std::get_if<double>(&value)) return FormatDouble(*d);
  if (const std::string* s = std::get_if<std::string>(&value)) return Quote(*s);
  std::string text = "[";
  for (double element : std::get<ParamList>(value)) text += (text.size() > 1 ? ", " : "") + FormatDouble(element);
  return text + "]";
}

std::string JoinKey(const std::string& prefix, const std::string& name) {
  return prefix.empty() ? name : prefix + "/" + name;
}

const ParamValue* ParamMap::Find(const std::string& key) const {
  const auto it = values_.find(key);
  return it == values_.end() ? nullptr : &it->second;
}

std::vector<std::string> ParamMap::KeysUnder(const std::string& prefix) const {
  std::vector<std::string> keys;
  for (const auto& [key, value] : values_) {
    if (IsUnder(key, prefix)) keys.push_back(key);
  }
  return keys;
}

void ParamMap::Merge(const ParamMap& overrides) {
  for (const auto& [key, value] : overrides.values_) values_[key] = value;
}

Result<ParamMap> ParamMapFromYaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return Status::Error(Where(source, e.mark) + "malformed YAML: " + e.msg);
  }
  ParamMap params;
  Status status;
  if (root.IsMap()) {
    YamlFlattener(source, &params, &status).Map(root, "");
  } else if (!root.IsNull()) {
    status.Add(Where(source, root.Mark()) + "the top level must be a map of parameters (name: value)");
  }
  if (!status.ok()) return status;
  return params;
}

Result<ParamMap> LoadParamFileIfGiven(const std::string& path) {
  if (path.empty()) return ParamMap();
  return LoadParamFile(path);
}

Result<ParamMap> LoadParamFile(const std::string& path) {
  std::ifstream file(path);
  if (!file) return Status::Error("cannot read parameter file " + path);
  std::stringstream text;
  text << file.rdbuf();
  if (file.bad()) return Status::Error("cannot read parameter file " + path);
  return ParamMapFromYaml(text.str(), path);
}

// ---- ranges, help, defaults ----------------------------------------------------------------

bool Range::Contains(double value) const {
  if (!std::isfinite(value)) return false;
  if (min && (min_inclusive ? value < *min : value <= *min)) return false;
  if (max && (max_inclusive ? value > *max : value >= *max)) return false;
  return true;
}

std::string Range::ToString() const {
  const std::string lo = min ? (min_inclusive ? "[" : "(") + FormatBound(*min) : "(-inf";
  const std::string hi = max ? FormatBound(*max) + (max_inclusive ? "]" : ")") : "inf)";
  return lo + ", " + hi;
}

namespace {

// What restricts the value beyond its type: ", range (0, 10]", ", one of 'a', 'b'", or "".
std::string ConstraintSuffix(const OptionInfo& info) {
  const bool bounded = info.range.min.has_value() || info.range.max.has_value();
  switch (info.type) {
    case ParamType::kInt:
    case ParamType::kDouble: return bounded ? ", range " + info.range.ToString() : "";
    case ParamType::kDoubleList: return bounded ? ", each in " + info.range.ToString() : "";
    case ParamType::kString: return info.allowed.empty() ? "" : ", one of " + JoinQuoted(info.allowed);
    case ParamType::kBool: return "";
  }
  return "";
}

}  // namespace

std::string DescribeOptions(const std::vector<DeclaredOption>& options) {
  std::string text;
  for (const DeclaredOption& option : options) {
    const OptionInfo& info = option.info;
    const std::string value = info.required ? "required" : "default " + FormatValue(info.default_value);
    text += "  " + option.key + " (" + TypeName(info.type) + ", " + value + ConstraintSuffix(info) + ")" +
            DocSuffix(info) + "\n";
  }
  return text;
}

std::string DefaultsYaml(const std::vector<DeclaredOption>& options) {
  std::string text;
  std::vector<std::string> open;  // the sections the previous option was written in
  for (const DeclaredOption& option : options) {
    std::vector<std::string> path = SplitKey(option.key);
    const std::string name = path.back();
    path.pop_back();
    std::size_t common = 0;
    while (common < open.size() && common < path.size() && open[common] == path[common]) ++common;
    open.resize(common);
    for (std::size_t depth = common; depth < path.size(); ++depth) {
      text += std::string(2 * depth, ' ') + path[depth] + ":\n";
      open.push_back(path[depth]);
    }
    const std::string indent(2 * path.size(), ' ');
    const OptionInfo& info = option.info;
    text += indent + "# " + (info.doc.empty() ? "" : info.doc + " ") + "(" + TypeName(info.type) +
            ConstraintSuffix(info) + ")\n";
    if (info.required) {
      text += indent + "# " + name + ": required, no default\n";
    } else {
      text += indent + name + ": " + FormatValue(info.default_value) + "\n";
    }
  }
  return text;
}

Status RejectKeysOutside(const ParamMap& params, const std::vector<std::string>& sections) {
  Status status;
  for (const auto& [key, value] : params.values()) {
    const bool known = std::any_of(sections.begin(), sections.end(),
                                   [&key = key](const std::string& section) { return IsUnder(key, section); });
    if (known) continue;
    const std::vector<std::string> segments = SplitKey(key);
    std::string problem = "unknown parameter " + Quote(key);
    if (std::optional<std::string> section = ClosestMatch(segments.front(), sections)) {
      problem += " (did you mean " + Quote(*section + key.substr(segments.front().size())) + "?)";
    } else {
      problem += " (the sections here are " + JoinQuoted(sections) + ")";
    }
    status.Add(problem);
  }
  return status;
}

// ---- the steps of loading ------------------------------------------------------------------

namespace params_detail {

std::optional<ParamValue> Convert(const OptionInfo& info, const std::string& key, const ParamValue& value,
                                  Status* status) {
  std::optional<ParamValue> converted;
  const ParamType given = TypeOf(value);
  if (given == info.type) {
    converted = value;
  } else if (info.type == ParamType::kDouble && given == ParamType::kInt) {
    converted = static_cast<double>(std::get<std::int64_t>(value));
  } else {
    std::string problem = "parameter " + Quote(key) + " must be " + WithArticle(info.type) + ", got " +
                          TypeName(given) + " " + FormatValue(value);
    const std::string* text = std::get_if<std::string>(&value);
    if (text != nullptr && (info.type == ParamType::kDouble || info.type == ParamType::kInt) &&
        LooksLikeNumber(*text)) {
      problem += " (YAML 1.1, which rosparam also uses, reads a number as text unless a double has a '.' "
                 "and a signed exponent, e.g. 1.0e-3)";
    }
    status->Add(problem + DocSuffix(info));
    return std::nullopt;
  }
  if (info.type == ParamType::kInt) {
    const std::int64_t i = std::get<std::int64_t>(*converted);
    if (i < std::numeric_limits<int>::min() || i > std::numeric_limits<int>::max()) {
      status->Add("parameter " + Quote(key) + " = " + FormatValue(*converted) + " does not fit in an int" +
                  DocSuffix(info));
      return std::nullopt;
    }
  }
  if (!CheckValue(info, key, *converted, status)) return std::nullopt;
  return converted;
}

bool CheckValue(const OptionInfo& info, const std::string& key, const ParamValue& value, Status* status) {
  const std::string subject = "parameter " + Quote(key) + " = " + FormatValue(value);
  if (const double* d = std::get_if<double>(&value)) {
    if (!info.range.Contains(*d)) {
      status->Add(subject + " is out of range " + info.range.ToString() + DocSuffix(info));
      return false;
    }
  } else if (const std::int64_t* i = std::get_if<std::int64_t>(&value)) {
    if (!info.range.Contains(static_cast<double>(*i))) {
      status->Add(subject + " is out of range " + info.range.ToString() + DocSuffix(info));
      return false;
    }
  } else if (const ParamList* list = std::get_if<ParamList>(&value)) {
    for (std::size_t index = 0; index < list->size(); ++index) {
      if (!info.range.Contains((*list)[index])) {
        status->Add(subject + ": element " + std::to_string(index) + " = " + FormatDouble((*list)[index]) +
                    " is out of range " + info.range.ToString() + DocSuffix(info));
        return false;
      }
    }
  } else if (const std::string* s = std::get_if<std::string>(&value)) {
    if (!info.allowed.empty() && std::find(info.allowed.begin(), info.allowed.end(), *s) == info.allowed.end()) {
      status->Add(subject + " is not one of " + JoinQuoted(info.allowed) + DocSuffix(info));
      return false;
    }
  }
  return true;
}

std::string MissingRequired(const OptionInfo& info, const std::string& key) {
  return "required parameter " + Quote(key) + " (" + TypeName(info.type) + ") is missing" + DocSuffix(info);
}

void ReportUnknownKeys(const ParamMap& params, const std::string& prefix, const std::vector<std::string>& declared,
                       Status* status) {
  const std::set<std::string> known(declared.begin(), declared.end());
  const std::size_t skip = prefix.empty() ? 0 : prefix.size() + 1;
  std::vector<std::string> relative;
  for (const std::string& key : declared) relative.push_back(key.substr(std::min(skip, key.size())));
  for (const std::string& key : params.KeysUnder(prefix)) {
    if (known.count(key) != 0) continue;
    if (key == prefix) {
      status->Add("parameter " + Quote(key) + " = " + FormatValue(*params.Find(key)) +
                  " must be a section of options (" + prefix + "/...), not a value");
      continue;
    }
    std::string problem = "unknown parameter " + Quote(key);
    if (std::optional<std::string> match = ClosestMatch(key.substr(skip), relative)) {
      problem += " (did you mean " + Quote(JoinKey(prefix, *match)) + "?)";
    }
    status->Add(problem);
  }
}

std::string RuleViolation(const std::string& description,
                          const std::vector<std::pair<std::string, ParamValue>>& values) {
  std::string text = "parameters must satisfy " + description + ":";
  for (std::size_t i = 0; i < values.size(); ++i) {
    text += (i == 0 ? " " : ", ") + Quote(values[i].first) + " = " + FormatValue(values[i].second);
  }
  return text;
}

void CheckOptionName(const std::string& name, const std::vector<std::string>& taken) {
  if (name.empty() || name.find('/') != std::string::npos) {
    throw std::logic_error("option name '" + name + "' must be non-empty and contain no '/'");
  }
  if (std::find(taken.begin(), taken.end(), name) != taken.end()) {
    throw std::logic_error("option '" + name + "' is declared twice");
  }
}

}  // namespace params_detail
}  // namespace sar_slam::core
