// The typed config: keys are declared with type, default, unit and range; config files (INI or
// JSON) and --set values are checked against the declarations, every problem is reported with
// the key, the value and what is allowed, and a resolved config reads back to the same values.

#include "IO/CommandLine.h"
#include "IO/ConfigFile.h"
#include "IO/InputError.h"
#include "IoTestSupport.h"

#include <gtest/gtest.h>

using namespace janssen;
using janssen::testing::TemporaryDirectory;

namespace {

ConfigSchema exampleSchema() {
    ConfigSchema schema;
    schema.addDouble("species.restitution", 0.8, "", "normal restitution", Range::leftOpen(0.0, 1.0));
    schema.addDouble("species.contact_time", 1e-4, "s", "contact duration", Range::positive());
    schema.addInteger("particles.count", 400, "", "number of particles", Range::atLeast(1));
    schema.addBool("output.progress", true, "progress line");
    schema.addString("walls.material", "glass", "wall material", {"glass", "steel"});
    schema.addString("output.name", "run", "base name");
    return schema;
}

/// The messages of the InputError that resolving these settings throws (none if it resolves).
std::vector<std::string> errorsOf(const std::vector<ConfigSetting>& settings) {
    try {
        Config::resolve(exampleSchema(), settings);
    } catch (const InputError& error) {
        return error.messages();
    }
    return {};
}

std::string onlyErrorOf(const std::vector<ConfigSetting>& settings) {
    const auto errors = errorsOf(settings);
    EXPECT_EQ(errors.size(), 1u);
    return errors.empty() ? "" : errors.front();
}

std::vector<std::string> fileErrors(const std::string& path) {
    try {
        readConfigFile(path);
    } catch (const InputError& error) {
        return error.messages();
    }
    return {};
}

} // namespace

TEST(Config, RangesPrintInIntervalNotationAndIncludeOnlyTheirClosedEnds) {
    EXPECT_EQ(Range::leftOpen(0, 1).toString(), "(0, 1]");
    EXPECT_EQ(Range::nonNegative().toString(), "[0, inf)");
    EXPECT_EQ(Range().toString(), "(-inf, inf)");
    EXPECT_FALSE(Range::leftOpen(0, 1).contains(0.0));
    EXPECT_TRUE(Range::leftOpen(0, 1).contains(1.0));
    EXPECT_TRUE(Range::rightOpen(0, 1).contains(0.0));
    EXPECT_FALSE(Range::rightOpen(0, 1).contains(1.0));
    EXPECT_FALSE(Range().contains(std::numeric_limits<double>::infinity()));
}

TEST(Config, DefaultsFillEveryKeyAndTypedGettersReadThem) {
    const Config config(exampleSchema());
    EXPECT_EQ(config.get<double>("species.restitution"), 0.8);
    EXPECT_EQ(config.get<std::size_t>("particles.count"), 400u);
    EXPECT_EQ(config.get<int>("particles.count"), 400);
    EXPECT_TRUE(config.get<bool>("output.progress"));
    EXPECT_EQ(config.get<std::string>("walls.material"), "glass");
    // Asking for an undeclared key, or with the wrong type, is a programming error.
    EXPECT_THROW(config.get<double>("species.nothing"), std::logic_error);
    EXPECT_THROW(config.get<double>("particles.count"), std::logic_error);
}

TEST(Config, ABadDeclarationIsAProgrammingError) {
    ConfigSchema schema = exampleSchema();
    EXPECT_THROW(schema.addDouble("species.restitution", 0.5, "", "again"), std::logic_error);
    EXPECT_THROW(schema.addDouble("nosection", 0.5, "", "no section"), std::logic_error);
    EXPECT_THROW(schema.addDouble("species.damping", -1.0, "", "outside", Range::positive()),
                 std::logic_error);
    EXPECT_THROW(schema.setDefault("species.restitution", 2.0), std::logic_error);
    EXPECT_THROW(schema.setDefault("species.restitution", std::string("high")), std::logic_error);
    schema.setDefault("species.restitution", 0.5);
    EXPECT_EQ(Config(schema).get<double>("species.restitution"), 0.5);
}

TEST(Config, AValueOutsideItsRangeNamesKeyValueAndRange) {
    EXPECT_EQ(onlyErrorOf({{"species.restitution", "1.5"}}),
              "config key 'species.restitution' = 1.5 is outside its allowed range (0, 1]");
    EXPECT_EQ(onlyErrorOf({{"species.restitution", "0"}}),
              "config key 'species.restitution' = 0 is outside its allowed range (0, 1]");
    EXPECT_EQ(onlyErrorOf({{"particles.count", "0"}}),
              "config key 'particles.count' = 0 is outside its allowed range [1, inf)");
    EXPECT_EQ(onlyErrorOf({{"walls.material", "wood"}}),
              "config key 'walls.material' = 'wood' is not one of the allowed values: glass, steel");
}

TEST(Config, AValueOfTheWrongTypeNamesKeyValueAndType) {
    EXPECT_EQ(onlyErrorOf({{"species.restitution", "high"}}),
              "config key 'species.restitution' = 'high' is not a number");
    EXPECT_EQ(onlyErrorOf({{"particles.count", "12.5"}}),
              "config key 'particles.count' = '12.5' is not an integer");
    EXPECT_EQ(onlyErrorOf({{"output.progress", "maybe"}}),
              "config key 'output.progress' = 'maybe' is not a bool (true or false)");
    EXPECT_EQ(onlyErrorOf({{"species.contact_time", "inf"}}),
              "config key 'species.contact_time' = 'inf' is not a number");
}

TEST(Config, AnUnknownKeyIsAnErrorThatSuggestsTheKeyMeant) {
    EXPECT_EQ(
        onlyErrorOf({{"species.restitutoin", "0.5"}}),
        "unknown config key 'species.restitutoin' = 0.5; did you mean 'species.restitution'? (--help lists "
        "every key)");
    EXPECT_EQ(
        onlyErrorOf({{"walls.count", "3"}}),
        "unknown config key 'walls.count' = 3; did you mean 'particles.count'? (--help lists every key)");
}

TEST(Config, EveryErrorIsCollectedAndNothingResolves) {
    const auto errors =
        errorsOf({{"species.restitution", "1.5"}, {"particles.count", "many"}, {"bogus.key", "1"}});
    ASSERT_EQ(errors.size(), 3u);
    EXPECT_NE(errors[0].find("species.restitution"), std::string::npos);
    EXPECT_NE(errors[1].find("particles.count"), std::string::npos);
    EXPECT_NE(errors[2].find("bogus.key"), std::string::npos);
}

TEST(Config, LaterSettingsWinAndValuesAreParsedLeniently) {
    const Config config = Config::resolve(exampleSchema(), {{"species.restitution", "0.5"},
                                                            {"species.restitution", " 0.25 "},
                                                            {"particles.count", "+12"},
                                                            {"output.progress", "off"}});
    EXPECT_EQ(config.get<double>("species.restitution"), 0.25);
    EXPECT_EQ(config.get<int>("particles.count"), 12);
    EXPECT_FALSE(config.get<bool>("output.progress"));
}

TEST(Config, IniAndJsonFilesGiveTheSameConfig) {
    const TemporaryDirectory directory;
    const std::string ini =
        directory.write("a.ini", "; a comment\n[species]\nrestitution = 0.6\ncontact_time = 2e-4\n"
                                 "[particles]\ncount = 7\n[output]\nprogress = false\n"
                                 "[walls]\nmaterial = steel\n");
    const std::string json = directory.write(
        "a.json", R"({"species": {"restitution": 0.6, "contact_time": 2e-4}, "particles": {"count": 7},
                      "output": {"progress": false}, "walls": {"material": "steel"}})");
    const Config fromIni = Config::resolve(exampleSchema(), readConfigFile(ini));
    const Config fromJson = Config::resolve(exampleSchema(), readConfigFile(json));
    EXPECT_EQ(fromIni, fromJson);
    EXPECT_EQ(fromIni.get<double>("species.contact_time"), 2e-4);
    EXPECT_EQ(fromIni.get<std::string>("walls.material"), "steel");
    EXPECT_FALSE(Config(exampleSchema()) == fromIni);
}

TEST(Config, AMissingFileIsAnErrorNamingIt) {
    const TemporaryDirectory directory;
    const std::string missing = directory / "absent.ini";
    EXPECT_EQ(fileErrors(missing),
              std::vector<std::string>{"cannot read config file '" + missing + "': no such file"});
}

TEST(Config, AMalformedFileIsAnErrorNamingItAndTheLine) {
    const TemporaryDirectory directory;
    const std::string ini =
        directory.write("bad.ini", "[species]\nrestitution = 0.6\nthis line has no equals sign\n");
    const auto iniErrors = fileErrors(ini);
    ASSERT_EQ(iniErrors.size(), 1u);
    EXPECT_EQ(iniErrors[0].rfind("config file '" + ini + "' is malformed: line 3: ", 0), 0u) << iniErrors[0];

    const std::string json = directory.write("bad.json", "{\"species\": {\"restitution\": 0.6,}}");
    const auto jsonErrors = fileErrors(json);
    ASSERT_EQ(jsonErrors.size(), 1u);
    EXPECT_EQ(jsonErrors[0].rfind("config file '" + json + "' is malformed: line 1: ", 0), 0u)
        << jsonErrors[0];

    const std::string yaml = directory.write("run.yaml", "species:\n  restitution: 0.6\n");
    EXPECT_EQ(fileErrors(yaml),
              std::vector<std::string>{"config file '" + yaml +
                                       "' has an unknown format: its name must end in .ini or .json"});
}

TEST(Config, KeysNestedTooDeeplyOrOutsideASectionAreUnknownKeys) {
    const TemporaryDirectory directory;
    const std::string json = directory.write("deep.json", R"({"species": {"glass": {"restitution": 0.5}}})");
    const auto errors = errorsOf(readConfigFile(json));
    ASSERT_EQ(errors.size(), 1u);
    EXPECT_EQ(errors[0].rfind("unknown config key 'species.glass.restitution' = 0.5", 0), 0u) << errors[0];
    const std::string ini = directory.write("top.ini", "restitution = 0.5\n");
    EXPECT_EQ(errorsOf(readConfigFile(ini)).size(), 1u);
}

TEST(Config, TheResolvedConfigReadsBackToTheSameValues) {
    const Config config = Config::resolve(exampleSchema(), {{"species.restitution", "0.1"},
                                                            {"species.contact_time", "3.333333333333333e-05"},
                                                            {"particles.count", "123456789"},
                                                            {"output.progress", "no"},
                                                            {"output.name", "a name with spaces"}});
    const std::string ini = config.toIni();
    const Config readBack = Config::resolve(exampleSchema(), readIniText(ini, "the resolved config"));
    EXPECT_EQ(readBack, config);
    EXPECT_EQ(readBack.get<double>("species.contact_time"), 3.333333333333333e-05);
    EXPECT_EQ(readBack.toIni(), ini);
    EXPECT_NE(ini.find("[species]\nrestitution=0.1\n"), std::string::npos) << ini;
}

TEST(Config, TheKernelsStandardKeysAreDeclaredWithTheirDefaults) {
    janssen::testing::TinyScene scene;
    const Config config = scene.defaultConfig();
    EXPECT_EQ(config.get<double>("time.step_fraction"), 0.02);
    EXPECT_EQ(config.get<double>("time.max"), 0.01); // the scene's own default
    EXPECT_EQ(config.get<double>("output.vtk_interval"), 0.0);
    EXPECT_EQ(config.get<std::uint64_t>("output.restart_interval"), 0u);
    EXPECT_EQ(config.get<std::string>("output.name"), "tiny");
    EXPECT_EQ(config.schema().find("time.step_fraction")->allowedText(), "(0, 0.2]");
    EXPECT_EQ(config.schema().find("time.max")->unit, "s");
}
