// The settings registry: the one door at which bad input is refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/settings.hpp"

namespace clogsim {
namespace {

struct Fixture : ::testing::Test {
  double length = 1.5;
  int count = 3;
  bool flag = false;
  std::string mode = "a";
  std::uint64_t seed = 7;
  SettingsRegistry r;
  void SetUp() override {
    r.add("box.length", &length, "m", "a length", {0.0, 10.0, true});
    r.add("box.count", &count, "a count", 1, 5);
    r.add("box.flag", &flag, "a flag");
    r.add("other.mode", &mode, "a mode", {"a", "b"});
    r.add("other.seed", &seed, "a seed");
  }
  std::string error_of(const std::string& key, const std::string& value) {
    try {
      r.set(key, value);
    } catch (const SettingsError& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(Fixture, SetsValuesOfEveryType) {
  r.set("box.length", "2.25");
  r.set("box.count", " 5 ");
  r.set("box.flag", "true");
  r.set("other.mode", "b");
  r.set("other.seed", "18446744073709551615");
  EXPECT_EQ(length, 2.25);
  EXPECT_EQ(count, 5);
  EXPECT_TRUE(flag);
  EXPECT_EQ(mode, "b");
  EXPECT_EQ(seed, 18446744073709551615ULL);
}

TEST_F(Fixture, UnknownKeySuggestsTheNearestName) {
  const std::string e = error_of("box.lenght", "1");
  EXPECT_NE(e.find("unknown setting 'box.lenght'"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'box.length'"), std::string::npos) << e;
}

TEST_F(Fixture, RefusesNonNumbers) {
  EXPECT_NE(error_of("box.length", "abc").find("box.length = 'abc' is not a finite number"),
            std::string::npos);
  EXPECT_NE(error_of("box.length", "1.5m").find("not a finite number"), std::string::npos);
  EXPECT_NE(error_of("box.length", "nan").find("not a finite number"), std::string::npos);
  EXPECT_NE(error_of("box.count", "2.5").find("not a whole number"), std::string::npos);
  EXPECT_NE(error_of("other.seed", "-1").find("not a whole number"), std::string::npos);
  // A seed is digits only: strtoull took "+5" as 5.
  EXPECT_NE(error_of("other.seed", "+5").find("not a whole number"), std::string::npos);
  EXPECT_NE(error_of("other.seed", "0x5").find("not a whole number"), std::string::npos);
  EXPECT_EQ(seed, 7u);  // unchanged by the refused values
  EXPECT_NE(error_of("box.flag", "maybe").find("not true or false"), std::string::npos);
  // The value as read, without its blanks (it said "box.count = ' abc'").
  EXPECT_NE(error_of("box.count", " abc").find("box.count = 'abc' is not a whole number"),
            std::string::npos);
  // Hexadecimal, which strtod reads (0x10 was 16), is no physicist's number.
  EXPECT_NE(error_of("box.length", "0x1").find("not a finite number"), std::string::npos);
  EXPECT_NE(error_of("box.length", "0X1p1").find("not a finite number"), std::string::npos);
  EXPECT_EQ(length, 1.5);  // unchanged by the refused values
}

// True and False (Python's spelling) are read as true and false: only "True" was refused.
TEST_F(Fixture, BooleansInAnyCase) {
  r.set("box.flag", "False");
  EXPECT_FALSE(flag);
  r.set("box.flag", " TRUE ");
  EXPECT_TRUE(flag);
  EXPECT_NE(error_of("box.flag", "T").find("nor 1 or 0, yes or no, on or off"), std::string::npos);
}

// A list that ends with a comma has an empty last entry, as one with ",," has one inside.
// An INI file saved by an editor that marks UTF-8 (a byte-order mark first) is read: its first
// line was refused as "got '\xEF\xBB\xBF[box]'".
TEST_F(Fixture, AnIniFileWithAByteOrderMarkIsRead) {
  const auto path = std::filesystem::temp_directory_path() / "clogsim_settings_bom.ini";
  std::ofstream(path) << "\xEF\xBB\xBF[box]\nlength = 3.5\n";
  r.load_ini(path);
  EXPECT_EQ(length, 3.5);
  std::filesystem::remove(path);
}

// A binary file given as a config (an executable, say): its first line was quoted whole in the
// refusal, escape sequences and all. The refusal quotes 80 bytes; main prints it through
// printable(), which escapes control bytes.
TEST_F(Fixture, ABinaryLineIsQuotedShortAndPrintable) {
  const auto path = std::filesystem::temp_directory_path() / "clogsim_settings_binary.ini";
  const std::string line = std::string("\x7f") + "ELF\x1b[31m" + std::string(500, 'x');
  std::ofstream(path, std::ios::binary) << line << "\n";
  try {
    r.load_ini(path);
    ADD_FAILURE() << "a binary line was read as a setting";
  } catch (const SettingsError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("got '" + line.substr(0, 80) + "...'"), std::string::npos) << what;
    EXPECT_LT(what.size(), 200u);
    const std::string shown = printable(what);
    EXPECT_NE(shown.find("got '\\x7fELF\\x1b[31m"), std::string::npos) << shown;
    for (const char c : shown) EXPECT_FALSE(c == '\x1b' || c == '\x7f');
  }
  std::filesystem::remove(path);
  EXPECT_EQ(printable("a\tb\nc\rd"), "a\tb\nc\\x0dd");  // tab and line break stay
  EXPECT_EQ(excerpt("abcdef", 3), "abc...");
  EXPECT_EQ(excerpt("abc", 3), "abc");
}

TEST(SplitList, ATrailingCommaIsAnEmptyEntry) {
  EXPECT_EQ(split_list("k", "0.2, 0.4"), (std::vector<std::string>{"0.2", "0.4"}));
  for (const std::string text : {"0.2,0.4,", "0.2,,0.4", "0.2, 0.4 , "})
    EXPECT_THROW(split_list("k", text), SettingsError) << text;
}

TEST_F(Fixture, RefusesOutOfRangeWithTheRange) {
  const std::string e = error_of("box.length", "0");
  EXPECT_NE(e.find("box.length = 0 is outside the allowed range (0, 10] m"), std::string::npos)
      << e;
  EXPECT_NE(error_of("box.count", "6").find("[1, 5]"), std::string::npos);
  EXPECT_NE(error_of("other.mode", "c").find("one of a b"), std::string::npos);
}

TEST_F(Fixture, ReadsIniFilesAndAssignments) {
  const auto path = std::filesystem::temp_directory_path() / "clogsim_settings_test.ini";
  {
    std::ofstream f(path);
    f << "# comment\n[box]\nlength = 3.5  ; trailing comment\ncount=2\n\n[other]\nmode = b\n";
  }
  r.load_ini(path);
  EXPECT_EQ(length, 3.5);
  EXPECT_EQ(count, 2);
  EXPECT_EQ(mode, "b");
  r.set_assignment("box.count=4");
  EXPECT_EQ(count, 4);
  EXPECT_THROW(r.set_assignment("box.count"), SettingsError);
  {
    std::ofstream f(path);
    f << "[box]\nwidth = 3\n";
  }
  try {
    r.load_ini(path);
    FAIL() << "unknown key accepted";
  } catch (const SettingsError& e) {
    EXPECT_NE(std::string(e.what()).find(":2: unknown setting 'box.width'"), std::string::npos)
        << e.what();
  }
  // The same key twice in one file (the later silently won).
  {
    std::ofstream f(path);
    f << "[box]\ncount = 2\nlength = 1\n[box]\ncount = 4\n";
  }
  try {
    r.load_ini(path);
    FAIL() << "a key set twice was accepted";
  } catch (const SettingsError& e) {
    EXPECT_NE(std::string(e.what()).find(":5: 'box.count' is set twice in this file (line 2 and "
                                         "here)"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove(path);
  EXPECT_THROW(r.load_ini(path), SettingsError);
}

// A '#' or ';' starts a comment only at the start of a line or after a blank: "run.out =
// runs/h#x" was read back as "runs/h", and a second run went to another folder. A string that
// could not be read back from an INI file is refused.
TEST(Settings, CommentsStartOnlyAfterABlankAndStringsReadBack) {
  EXPECT_EQ(comment_start("out = runs/h#x;y"), std::string::npos);
  EXPECT_EQ(comment_start("x = 3  # m"), 7u);
  EXPECT_EQ(comment_start("x = 3\t; m"), 6u);
  EXPECT_EQ(comment_start("# all"), 0u);
  std::string out = "x";
  double length = 0.0;
  SettingsRegistry r;
  r.add("run.out", &out, "a folder");
  r.add("run.length", &length, "m", "a length", {0.0, 10.0});
  const auto path = std::filesystem::temp_directory_path() / "clogsim_settings_hash.ini";
  std::ofstream(path) << "[run]\nout = runs/h#x;y   # where\nlength = 2.5; m\n";
  EXPECT_THROW(r.load_ini(path), SettingsError);  // "2.5;" is not a number: ';' after no blank
  std::ofstream(path) << "[run]\nout = runs/h#x;y   # where\nlength = 2.5 ; m\n";
  r.load_ini(path);
  EXPECT_EQ(out, "runs/h#x;y");
  EXPECT_EQ(length, 2.5);
  std::ofstream(path) << r.to_ini();
  out = "x";
  r.load_ini(path);
  EXPECT_EQ(out, "runs/h#x;y");
  try {  // a line break would end the line, and what follows would be read as a setting
    r.set("run.out", "nl\nlength = 1");
    ADD_FAILURE() << "accepted a line break";
  } catch (const SettingsError& e) {
    EXPECT_NE(std::string(e.what()).find("a line break would end the line"), std::string::npos)
        << e.what();
  }
  for (const char* bad : {"runs/h #x", "runs/h\t;x", "#x"}) {
    try {
      r.set("run.out", bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const SettingsError& e) {
      EXPECT_NE(std::string(e.what()).find("starts a comment"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(out, "runs/h#x;y");
  // A folder is not a config file (an ifstream opens it and reads nothing).
  EXPECT_THROW(r.load_ini(std::filesystem::temp_directory_path()), SettingsError);
  std::filesystem::remove(path);
}

// strtod flags an underflow with ERANGE: a tiny positive value was called "not a finite number".
// It is finite, and left to the range check; an overflow is still refused.
TEST_F(Fixture, ATinyNumberIsANumber) {
  r.set("box.length", "1e-310");
  EXPECT_EQ(length, 1e-310);
  EXPECT_NE(error_of("box.length", "1e-400").find("outside the allowed range"), std::string::npos)
      << error_of("box.length", "1e-400");  // 0, and the range is open at 0
  EXPECT_NE(error_of("box.length", "-1e-310").find("outside"), std::string::npos);
  EXPECT_NE(error_of("box.length", "1e999").find("is not a finite number"), std::string::npos);
}

TEST_F(Fixture, IniOutputReadsBackToTheSameValues) {
  length = 0.1 + 0.2;  // not exactly representable in short decimal
  count = 4;
  const std::string ini = r.to_ini();
  const auto path = std::filesystem::temp_directory_path() / "clogsim_roundtrip.ini";
  std::ofstream(path) << ini;
  length = 1.0;
  count = 1;
  r.load_ini(path);
  EXPECT_EQ(length, 0.1 + 0.2);
  EXPECT_EQ(count, 4);
  EXPECT_EQ(r.to_json()["box"]["count"], 4);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace clogsim
