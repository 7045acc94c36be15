#include "sar_slam/core/common/params.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace sar_slam::core {
namespace {

// A component with one option of every type and every kind of bound.
struct FilterOptions {
  double resolution = 0.05;         // (0, 10]
  int particles = 30;               // [1, 10000]
  bool fixed = false;
  std::string mode = "fast";        // 'fast' or 'exact'
  std::string frame = "map";        // any string
  ParamList weights = {0.5, 0.5};   // each in [0, 1]
  double ratio = 0.25;              // [0, 1)
  double low = 1.0;
  double high = 2.0;

  static const OptionSchema<FilterOptions>& Schema() {
    using O = FilterOptions;
    static const OptionSchema<O> schema =
        OptionSchema<O>()
            .Double("resolution", &O::resolution, Range::OpenClosed(0, 10), "cell size in metres")
            .Int("particles", &O::particles, Range::Closed(1, 10000), "number of particles")
            .Bool("fixed", &O::fixed, "keep the bounds fixed")
            .String("mode", &O::mode, {"fast", "exact"}, "matching mode")
            .String("frame", &O::frame, {}, "frame of the map")
            .DoubleList("weights", &O::weights, Range::Closed(0, 1), "mixture weights")
            .Double("ratio", &O::ratio, Range::ClosedOpen(0, 1), "fraction of beams dropped")
            .Double("low", &O::low, Range::Any(), "lower bound")
            .Double("high", &O::high, Range::Any(), "upper bound")
            .Rule("low < high", {"low", "high"}, [](const O& o) { return o.low < o.high; });
    return schema;
  }
  Status Validate() const { return Schema().Validate(*this); }
};

// A component with a required option.
struct DriverOptions {
  std::string port;
  double rate = 10.0;

  static const OptionSchema<DriverOptions>& Schema() {
    using O = DriverOptions;
    static const OptionSchema<O> schema = OptionSchema<O>()
                                              .String("port", &O::port, {}, "serial device of the laser")
                                              .Required()
                                              .Double("rate", &O::rate, Range::GreaterThan(0), "scans per second");
    return schema;
  }
};

// A node holding two components under sections of its own.
struct NodeOptions {
  int queue = 5;
  FilterOptions filter;
  DriverOptions driver;

  static const OptionSchema<NodeOptions>& Schema() {
    using O = NodeOptions;
    static const OptionSchema<O> schema = OptionSchema<O>()
                                              .Int("queue", &O::queue, Range::AtLeast(1), "subscriber queue size")
                                              .Nested("filter", &O::filter)
                                              .Nested("driver", &O::driver);
    return schema;
  }
};

// A node whose filter section starts from other defaults than FilterOptions{}'s.
struct TunedNodeOptions {
  FilterOptions filter = Tuned();

  static FilterOptions Tuned() {
    FilterOptions f;
    f.particles = 77;
    f.mode = "exact";
    return f;
  }
  static const OptionSchema<TunedNodeOptions>& Schema() {
    static const OptionSchema<TunedNodeOptions> schema =
        OptionSchema<TunedNodeOptions>().Nested("filter", &TunedNodeOptions::filter);
    return schema;
  }
};

ParamMap Params(std::initializer_list<std::pair<const std::string, ParamValue>> entries) {
  ParamMap params;
  for (const auto& [key, value] : entries) params.Set(key, value);
  return params;
}

ParamMap Yaml(const std::string& text) {
  Result<ParamMap> params = ParamMapFromYaml(text, "test.yaml");
  EXPECT_TRUE(params.ok()) << params.error();
  return params.ok() ? params.value() : ParamMap();
}

// The problems of a load that must fail.
std::vector<std::string> Problems(const ParamMap& params, const std::string& prefix = "filter") {
  Result<FilterOptions> options = LoadOptions<FilterOptions>(params, prefix);
  EXPECT_FALSE(options.ok());
  return options.status().problems();
}

FilterOptions Loaded(const ParamMap& params, const std::string& prefix = "filter") {
  Result<FilterOptions> options = LoadOptions<FilterOptions>(params, prefix);
  EXPECT_TRUE(options.ok()) << options.error();
  return options.ok() ? options.value() : FilterOptions{};
}

using Strings = std::vector<std::string>;

// ---- loading -------------------------------------------------------------------------------

TEST(ParamsLoad, EmptyMapGivesEveryDefault) {
  const FilterOptions options = Loaded(ParamMap());
  EXPECT_EQ(options.resolution, 0.05);
  EXPECT_EQ(options.particles, 30);
  EXPECT_FALSE(options.fixed);
  EXPECT_EQ(options.mode, "fast");
  EXPECT_EQ(options.frame, "map");
  EXPECT_EQ(options.weights, (ParamList{0.5, 0.5}));
  EXPECT_EQ(options.ratio, 0.25);
}

TEST(ParamsLoad, GivenValuesReplaceDefaultsAndOthersKeepThem) {
  const FilterOptions options = Loaded(Params({{"filter/resolution", 0.1},
                                               {"filter/particles", std::int64_t{200}},
                                               {"filter/fixed", true},
                                               {"filter/mode", std::string("exact")},
                                               {"filter/weights", ParamList{0.2, 0.3, 0.5}}}));
  EXPECT_EQ(options.resolution, 0.1);
  EXPECT_EQ(options.particles, 200);
  EXPECT_TRUE(options.fixed);
  EXPECT_EQ(options.mode, "exact");
  EXPECT_EQ(options.weights, (ParamList{0.2, 0.3, 0.5}));
  EXPECT_EQ(options.frame, "map");
  EXPECT_EQ(options.ratio, 0.25);
}

TEST(ParamsLoad, IntIsPromotedWhereADoubleIsExpected) {
  EXPECT_EQ(Loaded(Params({{"filter/resolution", std::int64_t{2}}})).resolution, 2.0);
}

TEST(ParamsLoad, EmptyPrefixReadsTopLevelKeys) {
  EXPECT_EQ(Loaded(Params({{"particles", std::int64_t{7}}}), "").particles, 7);
}

TEST(ParamsLoad, KeysOutsideThePrefixAreNotThisComponentsBusiness) {
  const FilterOptions options = Loaded(Params({{"other/resolution", std::string("x")}, {"filterx", 1.0}}));
  EXPECT_EQ(options.resolution, 0.05);
}

TEST(ParamsLoad, TypeMismatchNamesKeyExpectedTypeGivenValueAndDoc) {
  EXPECT_EQ(Problems(Params({{"filter/resolution", std::string("fine")}})),
            Strings{"parameter 'filter/resolution' must be a double, got string 'fine': cell size in metres"});
  EXPECT_EQ(Problems(Params({{"filter/particles", 2.5}})),
            Strings{"parameter 'filter/particles' must be an int, got double 2.5: number of particles"});
  EXPECT_EQ(Problems(Params({{"filter/particles", 2.0}})),
            Strings{"parameter 'filter/particles' must be an int, got double 2.0: number of particles"});
  EXPECT_EQ(Problems(Params({{"filter/fixed", std::int64_t{1}}})),
            Strings{"parameter 'filter/fixed' must be a bool, got int 1: keep the bounds fixed"});
  EXPECT_EQ(Problems(Params({{"filter/frame", std::int64_t{3}}})),
            Strings{"parameter 'filter/frame' must be a string, got int 3: frame of the map"});
  EXPECT_EQ(Problems(Params({{"filter/weights", 0.5}})),
            Strings{"parameter 'filter/weights' must be a list of doubles, got double 0.5: mixture weights"});
}

TEST(ParamsLoad, NumberWrittenAsYaml11TextGetsAHint) {
  EXPECT_EQ(Problems(Yaml("filter: {resolution: 5e-2}")),
            Strings{"parameter 'filter/resolution' must be a double, got string '5e-2' (YAML 1.1, which rosparam "
                    "also uses, reads a number as text unless a double has a '.' and a signed exponent, e.g. "
                    "1.0e-3): cell size in metres"});
}

TEST(ParamsLoad, OpenLowerBoundRejectsTheBoundItself) {
  EXPECT_EQ(Problems(Params({{"filter/resolution", 0.0}})),
            Strings{"parameter 'filter/resolution' = 0.0 is out of range (0, 10]: cell size in metres"});
  EXPECT_EQ(Problems(Params({{"filter/resolution", -0.05}})),
            Strings{"parameter 'filter/resolution' = -0.05 is out of range (0, 10]: cell size in metres"});
  EXPECT_EQ(Loaded(Params({{"filter/resolution", 1e-300}})).resolution, 1e-300);
}

TEST(ParamsLoad, ClosedUpperBoundAcceptsTheBoundAndNothingAbove) {
  EXPECT_EQ(Loaded(Params({{"filter/resolution", 10.0}})).resolution, 10.0);
  const double just_above = std::nextafter(10.0, 11.0);
  EXPECT_EQ(Problems(Params({{"filter/resolution", just_above}})),
            Strings{"parameter 'filter/resolution' = 10.000000000000002 is out of range (0, 10]: cell size in "
                    "metres"});
}

TEST(ParamsLoad, ClosedOpenRangeAcceptsLowerRejectsUpper) {
  EXPECT_EQ(Loaded(Params({{"filter/ratio", 0.0}})).ratio, 0.0);
  EXPECT_EQ(Loaded(Params({{"filter/ratio", std::nextafter(1.0, 0.0)}})).ratio, std::nextafter(1.0, 0.0));
  EXPECT_EQ(Problems(Params({{"filter/ratio", 1.0}})),
            Strings{"parameter 'filter/ratio' = 1.0 is out of range [0, 1): fraction of beams dropped"});
}

TEST(ParamsLoad, IntRangeIsInclusiveAtBothEnds) {
  EXPECT_EQ(Loaded(Params({{"filter/particles", std::int64_t{1}}})).particles, 1);
  EXPECT_EQ(Loaded(Params({{"filter/particles", std::int64_t{10000}}})).particles, 10000);
  EXPECT_EQ(Problems(Params({{"filter/particles", std::int64_t{0}}})),
            Strings{"parameter 'filter/particles' = 0 is out of range [1, 10000]: number of particles"});
  EXPECT_EQ(Problems(Params({{"filter/particles", std::int64_t{10001}}})),
            Strings{"parameter 'filter/particles' = 10001 is out of range [1, 10000]: number of particles"});
}

TEST(ParamsLoad, IntTooLargeForIntIsRejectedBeforeItsRange) {
  EXPECT_EQ(Problems(Params({{"filter/particles", std::int64_t{3000000000}}})),
            Strings{"parameter 'filter/particles' = 3000000000 does not fit in an int: number of particles"});
}

TEST(ParamsLoad, NanAndInfinityAreOutOfEveryRange) {
  EXPECT_EQ(Problems(Params({{"filter/low", std::numeric_limits<double>::quiet_NaN()}})),
            Strings{"parameter 'filter/low' = .nan is out of range (-inf, inf): lower bound"});
  EXPECT_EQ(Problems(Params({{"filter/low", -std::numeric_limits<double>::infinity()}})),
            Strings{"parameter 'filter/low' = -.inf is out of range (-inf, inf): lower bound"});
}

TEST(ParamsLoad, StringOutsideTheAllowedValues) {
  EXPECT_EQ(Problems(Params({{"filter/mode", std::string("slow")}})),
            Strings{"parameter 'filter/mode' = 'slow' is not one of 'fast', 'exact': matching mode"});
  EXPECT_EQ(Loaded(Params({{"filter/frame", std::string("anything goes")}})).frame, "anything goes");
}

TEST(ParamsLoad, ListElementsAreRangeCheckedOneByOne) {
  EXPECT_EQ(Loaded(Params({{"filter/weights", ParamList{0.0, 1.0}}})).weights, (ParamList{0.0, 1.0}));
  EXPECT_EQ(Loaded(Params({{"filter/weights", ParamList{}}})).weights, ParamList{});
  EXPECT_EQ(Problems(Params({{"filter/weights", ParamList{0.5, 1.5}}})),
            Strings{"parameter 'filter/weights' = [0.5, 1.5]: element 1 = 1.5 is out of range [0, 1]: mixture "
                    "weights"});
}

TEST(ParamsLoad, RequiredOptionMissingNamesItsKeyTypeAndDoc) {
  Result<DriverOptions> options = LoadOptions<DriverOptions>(ParamMap(), "laser");
  ASSERT_FALSE(options.ok());
  EXPECT_EQ(options.status().problems(),
            Strings{"required parameter 'laser/port' (string) is missing: serial device of the laser"});
}

TEST(ParamsLoad, RequiredOptionGivenLoads) {
  Result<DriverOptions> options = LoadOptions<DriverOptions>(Params({{"port", std::string("/dev/ttyACM0")}}));
  ASSERT_TRUE(options.ok()) << options.error();
  EXPECT_EQ(options.value().port, "/dev/ttyACM0");
  EXPECT_EQ(options.value().rate, 10.0);
}

TEST(ParamsLoad, UnknownKeyIsRejectedWithTheClosestDeclaredName) {
  EXPECT_EQ(Problems(Params({{"filter/resolutoin", 0.1}})),
            Strings{"unknown parameter 'filter/resolutoin' (did you mean 'filter/resolution'?)"});
  EXPECT_EQ(Problems(Params({{"filter/particle", std::int64_t{3}}})),
            Strings{"unknown parameter 'filter/particle' (did you mean 'filter/particles'?)"});
  EXPECT_EQ(Problems(Params({{"filter/Mode", std::string("fast")}})),
            Strings{"unknown parameter 'filter/Mode' (did you mean 'filter/mode'?)"});
  EXPECT_EQ(Problems(Params({{"filter/resolution/x", 1.0}})),
            Strings{"unknown parameter 'filter/resolution/x' (did you mean 'filter/resolution'?)"});
}

TEST(ParamsLoad, UnknownKeyFarFromEveryNameGetsNoSuggestion) {
  EXPECT_EQ(Problems(Params({{"filter/colour", std::string("red")}})), Strings{"unknown parameter 'filter/colour'"});
}

TEST(ParamsLoad, ValueAtThePrefixItselfIsNotASection) {
  EXPECT_EQ(Problems(Params({{"filter", 5.0}})),
            Strings{"parameter 'filter' = 5.0 must be a section of options (filter/...), not a value"});
}

TEST(ParamsLoad, EveryProblemIsReportedTogetherInDeclarationOrderThenUnknownKeys) {
  const Result<FilterOptions> options = LoadOptions<FilterOptions>(Params({{"filter/resolution", -1.0},
                                                                           {"filter/mode", std::string("slow")},
                                                                           {"filter/particles", 0.5},
                                                                           {"filter/zzz", true},
                                                                           {"filter/fxied", true}}),
                                                                   "filter");
  ASSERT_FALSE(options.ok());
  const Strings expected = {
      "parameter 'filter/resolution' = -1.0 is out of range (0, 10]: cell size in metres",
      "parameter 'filter/particles' must be an int, got double 0.5: number of particles",
      "parameter 'filter/mode' = 'slow' is not one of 'fast', 'exact': matching mode",
      "unknown parameter 'filter/fxied' (did you mean 'filter/fixed'?)",
      "unknown parameter 'filter/zzz'",
  };
  EXPECT_EQ(options.status().problems(), expected);
  EXPECT_EQ(options.error(), expected[0] + "\n" + expected[1] + "\n" + expected[2] + "\n" + expected[3] + "\n" +
                                 expected[4]);
}

TEST(ParamsLoad, RuleFailureQuotesTheValuesOfItsOptions) {
  EXPECT_EQ(Problems(Params({{"filter/low", 3.0}, {"filter/high", std::int64_t{3}}})),
            Strings{"parameters must satisfy low < high: 'filter/low' = 3.0, 'filter/high' = 3.0"});
}

TEST(ParamsLoad, RulesAreSkippedWhileAnOptionIsInvalid) {
  // low > high would break the rule, but the rejected resolution is reported alone.
  EXPECT_EQ(Problems(Params({{"filter/low", 3.0}, {"filter/high", 1.0}, {"filter/resolution", 0.0}})),
            Strings{"parameter 'filter/resolution' = 0.0 is out of range (0, 10]: cell size in metres"});
}

TEST(ParamsLoad, NestedSectionsLoadWithTheirFullKeys) {
  Result<NodeOptions> options =
      LoadOptions<NodeOptions>(Params({{"queue", std::int64_t{2}},
                                       {"filter/resolution", 0.2},
                                       {"driver/port", std::string("/dev/ttyUSB0")}}));
  ASSERT_TRUE(options.ok()) << options.error();
  EXPECT_EQ(options.value().queue, 2);
  EXPECT_EQ(options.value().filter.resolution, 0.2);
  EXPECT_EQ(options.value().filter.particles, 30);
  EXPECT_EQ(options.value().driver.port, "/dev/ttyUSB0");
}

TEST(ParamsLoad, NestedSectionsReportProblemsRulesAndUnknownKeysWithFullKeys) {
  Result<NodeOptions> options = LoadOptions<NodeOptions>(
      Params({{"filter/low", 5.0}, {"filter/resolutoin", 1.0}, {"fliter/mode", std::string("fast")}}), "");
  ASSERT_FALSE(options.ok());
  EXPECT_EQ(options.status().problems(),
            (Strings{"required parameter 'driver/port' (string) is missing: serial device of the laser",
                     "unknown parameter 'filter/resolutoin' (did you mean 'filter/resolution'?)",
                     "unknown parameter 'fliter/mode' (did you mean 'filter/mode'?)"}));

  options = LoadOptions<NodeOptions>(Params({{"filter/low", 5.0}, {"driver/port", std::string("p")}}), "");
  ASSERT_FALSE(options.ok());
  EXPECT_EQ(options.status().problems(),
            Strings{"parameters must satisfy low < high: 'filter/low' = 5.0, 'filter/high' = 2.0"});
}

TEST(ParamsValidate, CodeBuiltOptionsAreCheckedAgainstTheSameSchema) {
  EXPECT_TRUE(FilterOptions{}.Validate().ok());
  FilterOptions options;
  options.resolution = 0.0;
  options.mode = "slow";
  EXPECT_EQ(options.Validate().problems(),
            (Strings{"parameter 'resolution' = 0.0 is out of range (0, 10]: cell size in metres",
                     "parameter 'mode' = 'slow' is not one of 'fast', 'exact': matching mode"}));
  options = FilterOptions{};
  options.low = 9.0;
  EXPECT_EQ(options.Validate().problems(), Strings{"parameters must satisfy low < high: 'low' = 9.0, 'high' = 2.0"});
  EXPECT_EQ(FilterOptions::Schema().Validate(options, "node/filter").problems(),
            Strings{"parameters must satisfy low < high: 'node/filter/low' = 9.0, 'node/filter/high' = 2.0"});
}

// ---- schema mistakes are programming errors ------------------------------------------------

struct Twice {
  double a = 0.0;
  double b = 0.0;
};

TEST(ParamsSchema, DeclarationMistakesThrowLogicError) {
  EXPECT_THROW(OptionSchema<Twice>().Double("a", &Twice::a, Range::Any(), "").Double("a", &Twice::b, Range::Any(), ""),
               std::logic_error);
  EXPECT_THROW(OptionSchema<Twice>().Double("a/b", &Twice::a, Range::Any(), ""), std::logic_error);
  EXPECT_THROW(OptionSchema<Twice>().Double("", &Twice::a, Range::Any(), ""), std::logic_error);
  EXPECT_THROW(OptionSchema<Twice>().Required(), std::logic_error);
  EXPECT_THROW(OptionSchema<Twice>().Double("a", &Twice::a, Range::Any(), "").Rule("a < c", {"a", "c"},
                                                                                    [](const Twice&) { return true; }),
               std::logic_error);
}

TEST(ParamsSchema, ResultValueOfAFailureThrowsStatusErrorWithTheMessage) {
  const Result<FilterOptions> options = LoadOptions<FilterOptions>(Params({{"filter/zzz", 1.0}}), "filter");
  try {
    (void)options.value();
    FAIL() << "value() of a failed result returned";
  } catch (const StatusError& e) {
    EXPECT_STREQ(e.what(), "unknown parameter 'filter/zzz'");
  }
  EXPECT_THROW(Result<int>(Status::Ok()), std::invalid_argument);
}

// ---- documentation -------------------------------------------------------------------------

TEST(ParamsDescribe, OneLinePerOptionWithTypeDefaultRangeAndDoc) {
  EXPECT_EQ(DriverOptions::Schema().Describe("laser"),
            "  laser/port (string, required): serial device of the laser\n"
            "  laser/rate (double, default 10.0, range (0, inf)): scans per second\n");
  const std::string filter = FilterOptions::Schema().Describe();
  EXPECT_NE(filter.find("  particles (int, default 30, range [1, 10000]): number of particles\n"), std::string::npos);
  EXPECT_NE(filter.find("  mode (string, default 'fast', one of 'fast', 'exact'): matching mode\n"), std::string::npos);
  EXPECT_NE(filter.find("  weights (list of doubles, default [0.5, 0.5], each in [0, 1]): mixture weights\n"),
            std::string::npos);
  EXPECT_NE(filter.find("  fixed (bool, default false): keep the bounds fixed\n"), std::string::npos);
  EXPECT_NE(filter.find("  low (double, default 1.0): lower bound\n"), std::string::npos);
}

TEST(ParamsDescribe, DefaultsYamlIsNestedCommentedAndWritesRequiredOptionsAsComments) {
  EXPECT_EQ(DriverOptions::Schema().Defaults("robot/laser"),
            "robot:\n"
            "  laser:\n"
            "    # serial device of the laser (string)\n"
            "    # port: required, no default\n"
            "    # scans per second (double, range (0, inf))\n"
            "    rate: 10.0\n");
}

TEST(ParamsDescribe, DefaultsYamlLoadsBackToTheDefaults) {
  const std::string yaml = NodeOptions::Schema().Defaults();
  Result<ParamMap> params = ParamMapFromYaml(yaml, "defaults");
  ASSERT_TRUE(params.ok()) << params.error();
  ParamMap with_required = params.value();
  with_required.Set("driver/port", std::string("p"));
  Result<NodeOptions> options = LoadOptions<NodeOptions>(with_required);
  ASSERT_TRUE(options.ok()) << options.error() << "\n" << yaml;
  // Every declared key was written, with its default's type, except the required one.
  EXPECT_EQ(params.value().size(), NodeOptions::Schema().Declared().size() - 1);
  EXPECT_EQ(options.value().filter.weights, (ParamList{0.5, 0.5}));
  EXPECT_EQ(options.value().filter.mode, "fast");
  EXPECT_EQ(options.value().queue, 5);
}

TEST(ParamsDescribe, DeclaredListsNestedKeysInOrder) {
  const std::vector<DeclaredOption> declared = NodeOptions::Schema().Declared("node");
  ASSERT_EQ(declared.size(), 12u);
  EXPECT_EQ(declared[0].key, "node/queue");
  EXPECT_EQ(declared[1].key, "node/filter/resolution");
  EXPECT_EQ(declared[10].key, "node/driver/port");
  EXPECT_TRUE(declared[10].info.required);
  EXPECT_EQ(std::get<double>(declared[11].info.default_value), 10.0);
}

TEST(ParamsDescribe, NestedSectionsDocumentTheEnclosingStructsDefaults) {
  // What a key left out loads to, Declared() and the defaults YAML must say, not FilterOptions{}'s.
  const Result<TunedNodeOptions> loaded = TunedNodeOptions::Schema().Load(ParamMap{});
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  EXPECT_EQ(loaded.value().filter.particles, 77);
  const std::vector<DeclaredOption> declared = TunedNodeOptions::Schema().Declared();
  const auto find = [&](const std::string& key) {
    for (const DeclaredOption& d : declared) {
      if (d.key == key) return d.info.default_value;
    }
    ADD_FAILURE() << key << " not declared";
    return ParamValue{};
  };
  EXPECT_EQ(std::get<std::int64_t>(find("filter/particles")), 77);
  EXPECT_EQ(std::get<std::string>(find("filter/mode")), "exact");
  EXPECT_EQ(std::get<double>(find("filter/resolution")), FilterOptions{}.resolution);
  EXPECT_NE(TunedNodeOptions::Schema().Describe().find("filter/particles (int, default 77"), std::string::npos)
      << TunedNodeOptions::Schema().Describe();
}

TEST(ParamsFormat, ValuesReadAsTheirTypeInYaml) {
  EXPECT_EQ(FormatValue(5.0), "5.0");
  EXPECT_EQ(FormatValue(0.05), "0.05");
  EXPECT_EQ(FormatValue(-0.4), "-0.4");
  EXPECT_EQ(FormatValue(1e-7), "1.0e-07");
  EXPECT_EQ(FormatValue(2.5e20), "2.5e+20");
  EXPECT_EQ(FormatValue(std::numeric_limits<double>::infinity()), ".inf");
  EXPECT_EQ(FormatValue(std::int64_t{-3}), "-3");
  EXPECT_EQ(FormatValue(true), "true");
  EXPECT_EQ(FormatValue(std::string("it's")), "'it''s'");
  EXPECT_EQ(FormatValue(ParamList{}), "[]");
  EXPECT_EQ(FormatValue(ParamList{1.0, 0.5}), "[1.0, 0.5]");
  // Written doubles read back as the same double.
  for (double value : {1e-7, 2.5e20, 0.1, 1.0 / 3.0}) {
    Result<ParamMap> params = ParamMapFromYaml("v: " + FormatValue(value));
    ASSERT_TRUE(params.ok()) << params.error();
    EXPECT_EQ(std::get<double>(*params.value().Find("v")), value);
  }
}

TEST(ParamsRange, IntervalNotation) {
  EXPECT_EQ(Range::OpenClosed(0, 10).ToString(), "(0, 10]");
  EXPECT_EQ(Range::ClosedOpen(-0.5, 1).ToString(), "[-0.5, 1)");
  EXPECT_EQ(Range::AtLeast(0).ToString(), "[0, inf)");
  EXPECT_EQ(Range::LessThan(0).ToString(), "(-inf, 0)");
  EXPECT_EQ(Range::Any().ToString(), "(-inf, inf)");
  EXPECT_TRUE(Range::AtMost(1).Contains(1.0));
  EXPECT_FALSE(Range::AtLeast(0).Contains(std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(Range::Open(0, 1).Contains(0.0));
}

// ---- the flat tree and YAML ----------------------------------------------------------------

TEST(ParamsMap, KeysUnderMatchesWholeSegmentsOnly) {
  const ParamMap params = Params({{"grid", 1.0}, {"grid/a", 1.0}, {"grid/b/c", 1.0}, {"gridx", 1.0}, {"z", 1.0}});
  EXPECT_EQ(params.KeysUnder("grid"), (Strings{"grid", "grid/a", "grid/b/c"}));
  EXPECT_EQ(params.KeysUnder("grid/b"), (Strings{"grid/b/c"}));
  EXPECT_EQ(params.KeysUnder("").size(), 5u);
}

TEST(ParamsMap, MergeLetsTheLaterSourceWin) {
  ParamMap params = Params({{"a", 1.0}, {"b", 2.0}});
  params.Merge(Params({{"b", 3.0}, {"c", 4.0}}));
  EXPECT_EQ(params.size(), 3u);
  EXPECT_EQ(std::get<double>(*params.Find("a")), 1.0);
  EXPECT_EQ(std::get<double>(*params.Find("b")), 3.0);
  EXPECT_EQ(std::get<double>(*params.Find("c")), 4.0);
}

TEST(ParamsYaml, NestedMapsFlattenWithSlashes) {
  const ParamMap params = Yaml(
      "# a comment\n"
      "grid:\n"
      "  resolution: 0.05\n"
      "  bounds:\n"
      "    fixed: true\n"
      "pipeline: odometry\n"
      "dpslam/particles: 30\n");
  EXPECT_EQ(params.KeysUnder(""), (Strings{"dpslam/particles", "grid/bounds/fixed", "grid/resolution", "pipeline"}));
  EXPECT_EQ(std::get<double>(*params.Find("grid/resolution")), 0.05);
  EXPECT_EQ(std::get<bool>(*params.Find("grid/bounds/fixed")), true);
  EXPECT_EQ(std::get<std::string>(*params.Find("pipeline")), "odometry");
  EXPECT_EQ(std::get<std::int64_t>(*params.Find("dpslam/particles")), 30);
}

TEST(ParamsYaml, PlainScalarsAreTypedAsRosparamTypesThem) {
  const ParamMap params = Yaml(
      "b1: yes\nb2: Off\nb3: TRUE\n"
      "i1: -12\ni2: 0x1f\ni3: 017\ni4: 0b101\ni5: 1_000\ni6: 0\n"
      "d1: 1.5\nd2: 1.0e-3\nd3: .5\nd4: -.inf\nd5: 3.\n"
      "s1: 1e-3\ns2: '5'\ns3: \"true\"\ns4: map\ns5: 09\ns6: y\n"
      "l1: [1, 2.5, -3]\nl2: []\n");
  EXPECT_EQ(*params.Find("b1"), ParamValue(true));
  EXPECT_EQ(*params.Find("b2"), ParamValue(false));
  EXPECT_EQ(*params.Find("b3"), ParamValue(true));
  EXPECT_EQ(*params.Find("i1"), ParamValue(std::int64_t{-12}));
  EXPECT_EQ(*params.Find("i2"), ParamValue(std::int64_t{31}));
  EXPECT_EQ(*params.Find("i3"), ParamValue(std::int64_t{15}));
  EXPECT_EQ(*params.Find("i4"), ParamValue(std::int64_t{5}));
  EXPECT_EQ(*params.Find("i5"), ParamValue(std::int64_t{1000}));
  EXPECT_EQ(*params.Find("i6"), ParamValue(std::int64_t{0}));
  EXPECT_EQ(*params.Find("d1"), ParamValue(1.5));
  EXPECT_EQ(*params.Find("d2"), ParamValue(1.0e-3));
  EXPECT_EQ(*params.Find("d3"), ParamValue(0.5));
  EXPECT_EQ(*params.Find("d4"), ParamValue(-std::numeric_limits<double>::infinity()));
  EXPECT_EQ(*params.Find("d5"), ParamValue(3.0));
  EXPECT_EQ(*params.Find("s1"), ParamValue(std::string("1e-3")));
  EXPECT_EQ(*params.Find("s2"), ParamValue(std::string("5")));
  EXPECT_EQ(*params.Find("s3"), ParamValue(std::string("true")));
  EXPECT_EQ(*params.Find("s4"), ParamValue(std::string("map")));
  EXPECT_EQ(*params.Find("s5"), ParamValue(std::string("09")));
  EXPECT_EQ(*params.Find("s6"), ParamValue(std::string("y")));
  EXPECT_EQ(*params.Find("l1"), ParamValue(ParamList{1.0, 2.5, -3.0}));
  EXPECT_EQ(*params.Find("l2"), ParamValue(ParamList{}));
}

TEST(ParamsYaml, EmptyDocumentIsAnEmptyMap) {
  EXPECT_TRUE(Yaml("").empty());
  EXPECT_TRUE(Yaml("# only a comment\n").empty());
  EXPECT_TRUE(Yaml("grid: {}\n").empty());
}

Strings YamlProblems(const std::string& text) {
  Result<ParamMap> params = ParamMapFromYaml(text, "test.yaml");
  EXPECT_FALSE(params.ok());
  return params.status().problems();
}

TEST(ParamsYaml, MalformedYamlIsAnErrorWithTheLine) {
  const Strings problems = YamlProblems("grid:\n  resolution: [0.05, 0.1\n");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].rfind("test.yaml:", 0), 0u) << problems[0];
  EXPECT_NE(problems[0].find("malformed YAML: "), std::string::npos) << problems[0];

  const Strings indent = YamlProblems("a: 1\n b: 2\n");
  ASSERT_EQ(indent.size(), 1u);
  EXPECT_EQ(indent[0].rfind("test.yaml:2: malformed YAML: ", 0), 0u) << indent[0];
}

TEST(ParamsYaml, DeeplyNestedInputIsAnErrorNotACrash) {
  const std::string deep = "a: " + std::string(100000, '[') + std::string(100000, ']') + "\n";
  EXPECT_EQ(YamlProblems(deep).size(), 1u);
}

TEST(ParamsYaml, ValuesAParamMapCannotHoldAreErrorsWithTheirLines) {
  EXPECT_EQ(YamlProblems("- 1\n- 2\n"), Strings{"test.yaml:1: the top level must be a map of parameters (name: value)"});
  EXPECT_EQ(YamlProblems("just text\n"),
            Strings{"test.yaml:1: the top level must be a map of parameters (name: value)"});
  EXPECT_EQ(YamlProblems("grid:\n  resolution:\n"), Strings{"test.yaml:2: parameter 'grid/resolution' has no value"});
  EXPECT_EQ(YamlProblems("a: ~\n"), Strings{"test.yaml:1: parameter 'a' has no value"});
  EXPECT_EQ(YamlProblems("w: [1, two]\n"),
            Strings{"test.yaml:1: parameter 'w' must be a list of numbers; element 1 is string 'two'"});
  EXPECT_EQ(YamlProblems("w: [1, [2]]\n"),
            Strings{"test.yaml:1: parameter 'w' must be a list of numbers; element 1 is not a number"});
  EXPECT_EQ(YamlProblems("a: 99999999999999999999\n"),
            Strings{"test.yaml:1: parameter 'a': the integer 99999999999999999999 does not fit in 64 bits"});
  EXPECT_EQ(YamlProblems("a: 1.0e+999\n"),
            Strings{"test.yaml:1: parameter 'a': the number 1.0e+999 is outside the range of a double"});
  EXPECT_EQ(YamlProblems("a: !!float 1\n"),
            Strings{"test.yaml:1: parameter 'a': the YAML tag 'tag:yaml.org,2002:float' is not supported; write "
                    "the value without a tag"});
  EXPECT_EQ(YamlProblems("a//b: 1\n"), Strings{"test.yaml:1: key 'a//b' has an empty name part"});
  EXPECT_EQ(YamlProblems("[1]: 1\n"), Strings{"test.yaml:1: a key under the top level is not a plain name"});
}

TEST(ParamsYaml, KeyGivenTwiceIsAnError) {
  EXPECT_EQ(YamlProblems("grid:\n  resolution: 0.05\ngrid/resolution: 0.1\n"),
            Strings{"test.yaml:3: parameter 'grid/resolution' is given twice"});
}

TEST(ParamsYaml, EveryProblemOfAFileIsReported) {
  EXPECT_EQ(YamlProblems("a:\nb: [x]\nc: 1\n"),
            (Strings{"test.yaml:1: parameter 'a' has no value",
                     "test.yaml:2: parameter 'b' must be a list of numbers; element 0 is string 'x'"}));
}

TEST(ParamsYaml, MissingFileIsAnError) {
  Result<ParamMap> params = LoadParamFile("/nonexistent/sar_slam/params.yaml");
  ASSERT_FALSE(params.ok());
  EXPECT_EQ(params.error(), "cannot read parameter file /nonexistent/sar_slam/params.yaml");
}

// A tool without --config runs on the defaults; a --config it cannot read is still an error.
TEST(ParamsYaml, AnOptionalFileGivesTheDefaultsWhenNotGiven) {
  const Result<ParamMap> none = LoadParamFileIfGiven("");
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none.value().empty());
  const Result<ParamMap> missing = LoadParamFileIfGiven("/nonexistent/sar_slam/params.yaml");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error(), "cannot read parameter file /nonexistent/sar_slam/params.yaml");
  const Result<ParamMap> shipped = LoadParamFileIfGiven(std::string(SAR_SLAM_SOURCE_DIR) + "/config/dpslam.yaml");
  ASSERT_TRUE(shipped.ok()) << shipped.error();
  EXPECT_FALSE(shipped.value().empty());
}

TEST(ParamsSections, KeysOutsideTheSectionsAreRejectedWithASuggestion) {
  const ParamMap params = Params({{"grid/resolution", 0.05}, {"gird/resolution", 0.1}, {"colour", 1.0}});
  EXPECT_EQ(RejectKeysOutside(params, {"grid", "dpslam"}).problems(),
            (Strings{"unknown parameter 'colour' (the sections here are 'grid', 'dpslam')",
                     "unknown parameter 'gird/resolution' (did you mean 'grid/resolution'?)"}));
  EXPECT_TRUE(RejectKeysOutside(Params({{"grid/a", 1.0}, {"dpslam/b/c", 1.0}}), {"grid", "dpslam"}).ok());
}

}  // namespace
}  // namespace sar_slam::core
