// Typed, validated component options loaded from a flat parameter tree.
//
// A ParamMap holds parameters as '/'-joined keys ("grid/resolution") with bool, int, double, string
// or list-of-double values; it comes from a YAML file (offline tools) or from a ROS namespace
// (ros/param_loader.h), so both load the same options the same way.
//
// Each component declares its options once, in an OptionSchema: name, type, range or allowed
// values, whether it is required, and a doc string. The default is the value of the field in a
// default-constructed options struct, so the struct's member initializers are the only place a
// default is written (Cartographer-style typed options; one source of truth, unlike amcl's .cfg
// and code defaults). LoadOptions<T>(params, prefix) applies the defaults, type-checks, range-checks,
// rejects keys under the prefix that no option declares (Cartographer's
// CheckAllKeysWereUsedExactlyOnceAndReset), runs the struct's cross-field rules, and reports every
// problem it finds in one Status.
//
// Errors in parameters are returned, never thrown. Mistakes in a schema itself (an option declared
// twice, a rule naming an undeclared option) are programming errors: building the schema throws
// std::logic_error, which the component's unit test catches by calling Schema().
//
// Example:
//   struct ScanFilterOptions {
//     double max_range = 4.0;
//     int stride = 1;
//     static const OptionSchema<ScanFilterOptions>& Schema();
//     Status Validate() const { return Schema().Validate(*this); }
//   };
//   const OptionSchema<ScanFilterOptions>& ScanFilterOptions::Schema() {
//     static const OptionSchema<ScanFilterOptions> schema =
//         OptionSchema<ScanFilterOptions>()
//             .Double("max_range", &ScanFilterOptions::max_range, Range::OpenClosed(0, 100),
//                     "beams longer than this are dropped, metres")
//             .Int("stride", &ScanFilterOptions::stride, Range::AtLeast(1), "use every n-th beam");
//     return schema;
//   }
//   Result<ScanFilterOptions> options = LoadOptions<ScanFilterOptions>(params, "filter");
//   if (!options.ok()) { std::cerr << options.error() << "\n"; return 2; }
#pragma once

#include "sar_slam/core/common/status.h"

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace sar_slam::core {

// ---- values and the flat tree --------------------------------------------------------------

using ParamList = std::vector<double>;
/// One parameter value. Lists hold numbers only (ints in a list are stored as doubles).
using ParamValue = std::variant<bool, std::int64_t, double, std::string, ParamList>;

enum class ParamType { kBool, kInt, kDouble, kString, kDoubleList };

ParamType TypeOf(const ParamValue& value);
/// "bool", "int", "double", "string", "list of doubles".
const char* TypeName(ParamType type);
/// A value as it reads in a message or a YAML file: true, 3, 0.05, 5.0, 'text', [1.0, 2.5], .inf.
std::string FormatValue(const ParamValue& value);

/// prefix + "/" + name, or name alone when prefix is empty.
std::string JoinKey(const std::string& prefix, const std::string& name);

/// Parameters by '/'-joined key, sorted by key.
class ParamMap {
 public:
  /// Sets or replaces the value of `key`.
  void Set(const std::string& key, ParamValue value) { values_[key] = std::move(value); }
  /// The value of `key`, or nullptr when absent.
  const ParamValue* Find(const std::string& key) const;
  bool Contains(const std::string& key) const { return Find(key) != nullptr; }
  /// Keys equal to `prefix` or below it ("grid" matches "grid" and "grid/x", not "gridx");
  /// every key when `prefix` is empty.
  std::vector<std::string> KeysUnder(const std::string& prefix) const;
  /// Copies every entry of `overrides` into this map, replacing equal keys (a later source wins).
  void Merge(const ParamMap& overrides);

  std::size_t size() const { return values_.size(); }
  bool empty() const { return values_.empty(); }
  const std::map<std::string, ParamValue>& values() const { return values_; }

 private:
  std::map<std::string, ParamValue> values_;
};

/// Parses YAML text into a ParamMap: nested maps flatten with '/', sequences of numbers become
/// lists. Plain scalars are typed the way rosparam (PyYAML, YAML 1.1) types them, so a file means
/// the same to an offline tool and to roslaunch: true/false/yes/no/on/off are bools, 3 / 0x1f / 017
/// ints, 0.5 / 1.0e-3 / .inf doubles, and anything else (1e-3 included, which YAML 1.1 reads as
/// text) a string; quoted scalars are always strings. An empty document is an empty map.
/// @param source  names the text in error messages ("config/x.yaml").
/// @return the map, or every problem found, each naming source:line: malformed YAML, a top level
///         that is not a map, an empty value, a list holding anything but numbers, a key given twice.
Result<ParamMap> ParamMapFromYaml(const std::string& text, const std::string& source = "YAML text");

/// Reads and parses a YAML file (see ParamMapFromYaml); a missing or unreadable file is an error.
Result<ParamMap> LoadParamFile(const std::string& path);

/// LoadParamFile, or an empty map (every option at its default) when `path` is empty: a tool's
/// optional --config.
Result<ParamMap> LoadParamFileIfGiven(const std::string& path);

// ---- declaring options ---------------------------------------------------------------------

/// The allowed interval of a number (of each element, for a list). Bounds are inclusive or
/// exclusive as declared; a missing bound means unbounded but finite: NaN and +-inf are always
/// out of range.
struct Range {
  std::optional<double> min;
  std::optional<double> max;
  bool min_inclusive = true;
  bool max_inclusive = true;

  static Range Any() { return {}; }
  static Range AtLeast(double lo) { return {lo, std::nullopt, true, true}; }
  static Range GreaterThan(double lo) { return {lo, std::nullopt, false, true}; }
  static Range AtMost(double hi) { return {std::nullopt, hi, true, true}; }
  static Range LessThan(double hi) { return {std::nullopt, hi, true, false}; }
  /// [lo, hi]
  static Range Closed(double lo, double hi) { return {lo, hi, true, true}; }
  /// (lo, hi)
  static Range Open(double lo, double hi) { return {lo, hi, false, false}; }
  /// (lo, hi]
  static Range OpenClosed(double lo, double hi) { return {lo, hi, false, true}; }
  /// [lo, hi)
  static Range ClosedOpen(double lo, double hi) { return {lo, hi, true, false}; }

  bool Contains(double value) const;
  /// Interval notation: "(0, 10]", "[0, inf)", "(-inf, inf)".
  std::string ToString() const;
};

/// What a schema knows about one option.
struct OptionInfo {
  std::string name;  ///< relative to the component's prefix; no '/'
  ParamType type = ParamType::kDouble;
  bool required = false;
  ParamValue default_value;           ///< from the default-constructed struct; unused when required
  Range range;                        ///< numbers, and each element of a list
  std::vector<std::string> allowed;   ///< strings: the allowed values; empty = any string
  std::string doc;
};

/// An option with its full key, as listed by OptionSchema::Declared().
struct DeclaredOption {
  std::string key;
  OptionInfo info;
};

/// One line per option for --help: "  grid/resolution (double, default 0.05, range (0, 10]): doc".
std::string DescribeOptions(const std::vector<DeclaredOption>& options);
/// The defaults as a commented YAML document, nested as the keys are (required options are written
/// as comments, since they have no default). Parsing it and loading the options gives the defaults.
std::string DefaultsYaml(const std::vector<DeclaredOption>& options);

/// For a file that holds several components' sections ("grid", "dpslam"): one problem per key that
/// is under none of `sections`, with a suggestion when a section name is misspelt.
Status RejectKeysOutside(const ParamMap& params, const std::vector<std::string>& sections);

namespace params_detail {
// The non-template steps of loading, shared by every schema (params.cpp).

/// Converts a given value to the option's type (int is accepted where a double is expected) and
/// checks its range or allowed values; adds a problem naming `key` and returns nullopt otherwise.
std::optional<ParamValue> Convert(const OptionInfo& info, const std::string& key, const ParamValue& value,
                                  Status* status);
/// Adds a problem when a value (of the option's own type) is out of range or not allowed.
bool CheckValue(const OptionInfo& info, const std::string& key, const ParamValue& value, Status* status);
std::string MissingRequired(const OptionInfo& info, const std::string& key);
/// One problem per key under `prefix` that is not in `declared`, with a close-match suggestion.
void ReportUnknownKeys(const ParamMap& params, const std::string& prefix,
                       const std::vector<std::string>& declared, Status* status);
/// "parameters must satisfy RULE: 'k1' = v1, 'k2' = v2".
std::string RuleViolation(const std::string& description,
                          const std::vector<std::pair<std::string, ParamValue>>& values);
void CheckOptionName(const std::string& name, const std::vector<std::string>& taken);
}  // namespace params_detail

/// The declared options of the struct `Options` (which must be default-constructible: its
/// default-constructed value supplies every default). Built once, with chained calls, in the
/// struct's static Schema(). Each declaring call throws std::logic_error for an empty name, a name
/// containing '/', or a name declared twice.
template <typename Options>
class OptionSchema {
 public:
  OptionSchema& Bool(std::string name, bool Options::*field, std::string doc) {
    return AddLeaf(std::move(name), ParamType::kBool, field, Range::Any(), {}, std::move(doc));
  }
  /// An int option; the YAML or ROS value must be an integer (a double is a type error).
  OptionSchema& Int(std::string name, int Options::*field, Range range, std::string doc) {
    return AddLeaf(std::move(name), ParamType::kInt, field, range, {}, std::move(doc));
  }
  /// A double option; an integer value is accepted and converted.
  OptionSchema& Double(std::string name, double Options::*field, Range range, std::string doc) {
    return AddLeaf(std::move(name), ParamType::kDouble, field, range, {}, std::move(doc));
  }
  /// A string option; `allowed` lists its values (empty: any string).
  OptionSchema& String(std::string name, std::string Options::*field, std::vector<std::string> allowed,
                       std::string doc) {
    return AddLeaf(std::move(name), ParamType::kString, field, Range::Any(), std::move(allowed), std::move(doc));
  }
  /// A list of numbers; `element_range` applies to each element.
  OptionSchema& DoubleList(std::string name, ParamList Options::*field, Range element_range, std::string doc) {
    return AddLeaf(std::move(name), ParamType::kDoubleList, field, element_range, {}, std::move(doc));
  }

  /// Marks the option declared last as required: it has no default, and loading fails without it.
  /// @throws std::logic_error when the last declaration is not a plain option.
  OptionSchema& Required() {
    if (entries_.empty() || entries_.back().nested) {
      throw std::logic_error("OptionSchema::Required() must follow the declaration of an option");
    }
    entries_.back().info.required = true;
    return *this;
  }

  /// A section holding another component's options (Sub::Schema()) under `name`, e.g. a node's
  /// "grid" section; its keys, defaults and rules are loaded and checked with this schema's. Its
  /// defaults are this struct's (Options{}.*field), which may differ from Sub{}'s: a key left out
  /// keeps them, and Declared() documents them.
  template <typename Sub>
  OptionSchema& Nested(std::string name, Sub Options::*field) {
    params_detail::CheckOptionName(name, Names());
    Entry entry;
    entry.info.name = std::move(name);
    entry.nested = true;
    entry.load_nested = [field](const ParamMap& params, const std::string& key, Options* options,
                                Status* status, std::vector<std::string>* declared) {
      Sub::Schema().LoadFields(params, key, &(options->*field), status, declared);
    };
    entry.check_nested = [field](const Options& options, const std::string& key, Status* status) {
      Sub::Schema().CheckFields(options.*field, key, status);
    };
    entry.rules_nested = [field](const Options& options, const std::string& key, Status* status) {
      Sub::Schema().CheckRules(options.*field, key, status);
    };
    entry.declare_nested = [field](const std::string& key, const Options& defaults,
                                   std::vector<DeclaredOption>* out) {
      Sub::Schema().Declare(key, defaults.*field, out);
    };
    entries_.push_back(std::move(entry));
    return *this;
  }

  /// A cross-field rule, checked after every option has a valid value. `description` states what
  /// must hold ("log_odds_min < log_odds_max"); `names` are the options it involves, whose values
  /// are quoted when it fails. @throws std::logic_error when a name is not a declared option.
  OptionSchema& Rule(std::string description, std::vector<std::string> names,
                     std::function<bool(const Options&)> holds) {
    for (const std::string& name : names) {
      if (FindLeaf(name) == nullptr) {
        throw std::logic_error("OptionSchema::Rule '" + description + "' names undeclared option '" + name + "'");
      }
    }
    rules_.push_back({std::move(description), std::move(names), std::move(holds)});
    return *this;
  }

  /// Loads the options under `prefix` ("" = the whole map): defaults for what is absent, every
  /// given value converted and checked, unknown keys under the prefix rejected, then the rules
  /// (only when every option is valid, so a rule never reports on a rejected value).
  /// @return the options, or a Status with one problem per mistake found.
  Result<Options> Load(const ParamMap& params, const std::string& prefix = "") const {
    Options options{};
    Status field_problems;
    std::vector<std::string> declared;
    LoadFields(params, prefix, &options, &field_problems, &declared);
    Status status = field_problems;
    params_detail::ReportUnknownKeys(params, prefix, declared, &status);
    if (field_problems.ok()) CheckRules(options, prefix, &status);
    if (!status.ok()) return status;
    return options;
  }

  /// Checks options built in code: ranges, allowed values, then the rules. `prefix` only names the
  /// keys in the messages.
  Status Validate(const Options& options, const std::string& prefix = "") const {
    Status status;
    CheckFields(options, prefix, &status);
    if (status.ok()) CheckRules(options, prefix, &status);
    return status;
  }

  /// Every option with its full key under `prefix`, in declaration order, nested sections inline.
  std::vector<DeclaredOption> Declared(const std::string& prefix = "") const {
    std::vector<DeclaredOption> out;
    Declare(prefix, Options{}, &out);
    return out;
  }

  /// Help text: one line per option (see DescribeOptions).
  std::string Describe(const std::string& prefix = "") const { return DescribeOptions(Declared(prefix)); }
  /// The documented defaults as YAML (see DefaultsYaml).
  std::string Defaults(const std::string& prefix = "") const { return DefaultsYaml(Declared(prefix)); }

  // The steps of Load and Validate, public so that a schema can run a nested schema's steps.
  void LoadFields(const ParamMap& params, const std::string& prefix, Options* options, Status* status,
                  std::vector<std::string>* declared) const {
    for (const Entry& entry : entries_) {
      const std::string key = JoinKey(prefix, entry.info.name);
      if (entry.nested) {
        entry.load_nested(params, key, options, status, declared);
        continue;
      }
      declared->push_back(key);
      const ParamValue* given = params.Find(key);
      if (given == nullptr) {
        if (entry.info.required) status->Add(params_detail::MissingRequired(entry.info, key));
        continue;
      }
      std::optional<ParamValue> value = params_detail::Convert(entry.info, key, *given, status);
      if (value) entry.set(options, *value);
    }
  }
  void CheckFields(const Options& options, const std::string& prefix, Status* status) const {
    for (const Entry& entry : entries_) {
      const std::string key = JoinKey(prefix, entry.info.name);
      if (entry.nested) {
        entry.check_nested(options, key, status);
      } else {
        params_detail::CheckValue(entry.info, key, entry.get(options), status);
      }
    }
  }
  void CheckRules(const Options& options, const std::string& prefix, Status* status) const {
    for (const Entry& entry : entries_) {
      if (entry.nested) entry.rules_nested(options, JoinKey(prefix, entry.info.name), status);
    }
    for (const RuleEntry& rule : rules_) {
      if (rule.holds(options)) continue;
      std::vector<std::pair<std::string, ParamValue>> values;
      for (const std::string& name : rule.names) {
        values.emplace_back(JoinKey(prefix, name), FindLeaf(name)->get(options));
      }
      status->Add(params_detail::RuleViolation(rule.description, values));
    }
  }
  /// The options under `prefix` with the values of `defaults` as their defaults.
  void Declare(const std::string& prefix, const Options& defaults, std::vector<DeclaredOption>* out) const {
    for (const Entry& entry : entries_) {
      const std::string key = JoinKey(prefix, entry.info.name);
      if (entry.nested) {
        entry.declare_nested(key, defaults, out);
      } else {
        OptionInfo info = entry.info;
        if (!info.required) info.default_value = entry.get(defaults);
        out->push_back({key, std::move(info)});
      }
    }
  }

 private:
  struct Entry {
    OptionInfo info;
    std::function<ParamValue(const Options&)> get;
    std::function<void(Options*, const ParamValue&)> set;  // the value already has info.type
    bool nested = false;
    std::function<void(const ParamMap&, const std::string&, Options*, Status*, std::vector<std::string>*)>
        load_nested;
    std::function<void(const Options&, const std::string&, Status*)> check_nested;
    std::function<void(const Options&, const std::string&, Status*)> rules_nested;
    std::function<void(const std::string&, const Options&, std::vector<DeclaredOption>*)> declare_nested;
  };
  struct RuleEntry {
    std::string description;
    std::vector<std::string> names;
    std::function<bool(const Options&)> holds;
  };

  // The field's C++ type as stored in a ParamValue: int fields travel as int64.
  template <typename Field>
  using Stored = std::conditional_t<std::is_same_v<Field, int>, std::int64_t, Field>;

  template <typename Field>
  OptionSchema& AddLeaf(std::string name, ParamType type, Field Options::*field, Range range,
                        std::vector<std::string> allowed, std::string doc) {
    params_detail::CheckOptionName(name, Names());
    Entry entry;
    entry.info.name = std::move(name);
    entry.info.type = type;
    entry.info.range = range;
    entry.info.allowed = std::move(allowed);
    entry.info.doc = std::move(doc);
    entry.info.default_value = Stored<Field>(Options{}.*field);
    entry.get = [field](const Options& options) -> ParamValue { return Stored<Field>(options.*field); };
    entry.set = [field](Options* options, const ParamValue& value) {
      options->*field = static_cast<Field>(std::get<Stored<Field>>(value));
    };
    entries_.push_back(std::move(entry));
    return *this;
  }

  const Entry* FindLeaf(const std::string& name) const {
    for (const Entry& entry : entries_) {
      if (!entry.nested && entry.info.name == name) return &entry;
    }
    return nullptr;
  }
  std::vector<std::string> Names() const {
    std::vector<std::string> names;
    for (const Entry& entry : entries_) names.push_back(entry.info.name);
    return names;
  }

  std::vector<Entry> entries_;
  std::vector<RuleEntry> rules_;
};

/// Loads the options of type `Options` (which declares `static const OptionSchema<Options>&
/// Schema()`) from the keys under `prefix`; see OptionSchema::Load.
template <typename Options>
Result<Options> LoadOptions(const ParamMap& params, const std::string& prefix = "") {
  return Options::Schema().Load(params, prefix);
}

}  // namespace sar_slam::core
