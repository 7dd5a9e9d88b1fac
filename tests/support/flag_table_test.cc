// The flag table every program shares (support/program/include/aquavis/program/flag_table.h).
#include "aquavis/program/flag_table.h"

#include <gtest/gtest.h>

#include <limits>

#include "aquavis/program/build_info.h"

namespace aquavis::program {
namespace {

using Action = FlagTable::Action;

struct Values {
  std::string name = "pillars", out;
  bool quiet = false, reflection = true;
  int states = 30;
  double budget = 2.0;
  std::optional<double> voxel;
  std::vector<std::string> servers = {"127.0.0.1:50051"};
  std::vector<std::string> sections = {"a", "b"};
};

FlagTable Table(Values* v) {
  FlagTable t("prog", "Does things.");
  t.Positional("NAME", &v->name, "a scene", false);
  t.String("--out", &v->out, "FILE", "write here");
  t.Switch("--quiet", &v->quiet, "say less");
  t.Bool("--reflection", &v->reflection, "serve reflection");
  t.Int("--states", &v->states, 3, 500, "N", "states").Env("PROG_STATES");
  t.Number("--budget", &v->budget, 0, 3600, true, "SECONDS", "time");
  t.Number("--voxel", &v->voxel, -std::numeric_limits<double>::infinity(),
           std::numeric_limits<double>::infinity(), false, "M", "voxel edge");
  t.Strings("--server", &v->servers, "HOST:PORT", "a server").Env("PROG_SERVER");
  t.List("--sections", &v->sections, {"a", "b", "c"}, "LIST", "what to run");
  t.ExitCode(0, "done");
  t.ExitCode(1, "failed");
  return t;
}

// The text with every run of white space as one space (help wraps at 78 columns).
std::string Squash(const std::string& s) {
  std::string out;
  for (char c : s) {
    const bool space = c == ' ' || c == '\n';
    if (!(space && !out.empty() && out.back() == ' ')) out += space ? ' ' : c;
  }
  return out;
}

FlagTable::Result ParseArgs(FlagTable& t, const std::vector<std::string>& args,
                            std::map<std::string, std::string> env = {}) {
  return t.Parse(args, MapEnvironment(std::move(env)));
}

TEST(FlagTableTest, DefaultsStayWithoutArguments) {
  Values v;
  FlagTable t = Table(&v);
  EXPECT_EQ(ParseArgs(t, {}).action, Action::kRun);
  EXPECT_EQ(v.states, 30);
  EXPECT_EQ(v.servers, std::vector<std::string>{"127.0.0.1:50051"});
  EXPECT_FALSE(v.voxel.has_value());
  EXPECT_EQ(v.name, "pillars");
}

TEST(FlagTableTest, EveryFormIsParsed) {
  Values v;
  FlagTable t = Table(&v);
  const auto r = ParseArgs(
      t, {"shipwreck", "--out=x.json", "--quiet", "--no-reflection", "--states", "40",
          "--budget=0.5", "--voxel", "-1", "--server", "a:1", "--server=b:2", "--sections", "c,a"});
  ASSERT_EQ(r.action, Action::kRun) << r.error;
  EXPECT_EQ(v.name, "shipwreck");
  EXPECT_EQ(v.out, "x.json");
  EXPECT_TRUE(v.quiet);
  EXPECT_FALSE(v.reflection);
  EXPECT_EQ(v.states, 40);
  EXPECT_DOUBLE_EQ(v.budget, 0.5);
  ASSERT_TRUE(v.voxel.has_value());
  EXPECT_DOUBLE_EQ(*v.voxel, -1.0);  // unbounded: passed on for someone else to check
  EXPECT_EQ(v.servers, (std::vector<std::string>{"a:1", "b:2"}));  // replaces the default
  EXPECT_EQ(v.sections, (std::vector<std::string>{"c", "a"}));
}

TEST(FlagTableTest, BadInputNamesTheFlagOnce) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--frob"}, "--frob: unknown flag"},
      {{"--states"}, "--states: needs a value (N)"},
      {{"--states", "2"}, "--states: must be an integer in [3, 500], got 2"},
      {{"--states", "3x"}, "--states: not an integer: '3x'"},
      {{"--budget", "0"}, "--budget: must be a number in (0, 3600], got 0"},
      {{"--budget", "nan"}, "--budget: not a number: 'nan'"},
      {{"--quiet=yes"}, "--quiet: takes no value"},
      {{"--reflection=maybe"}, "--reflection: must be true or false, got 'maybe'"},
      {{"--sections", "a,,b"}, "--sections: empty item in 'a,,b'"},
      {{"--sections", "d"}, "--sections: 'd' is not one of a, b, c"},
      {{"--out", "a", "--out", "b"}, "--out: given more than once"},
      {{"one", "two"}, "'two': unexpected argument"},
  };
  for (const auto& [args, want] : cases) {
    Values v;
    FlagTable t = Table(&v);
    const auto r = ParseArgs(t, args);
    EXPECT_EQ(r.action, Action::kError) << want;
    EXPECT_EQ(r.error, want);
  }
}

TEST(FlagTableTest, UnknownFlagsWinOverHelpAndHelpOverValues) {
  Values v;
  FlagTable t = Table(&v);
  EXPECT_EQ(ParseArgs(t, {"--help", "--frob"}).action, Action::kError);
  // --help beside a bad value is still help: values are checked after it.
  EXPECT_EQ(ParseArgs(t, {"--states", "bad", "-h"}).action, Action::kHelp);
  EXPECT_EQ(v.states, 30);  // nothing was stored
  EXPECT_EQ(ParseArgs(t, {"--version"}).action, Action::kVersion);
  EXPECT_EQ(ParseArgs(t, {"--list-flags"}).action, Action::kList);
}

TEST(FlagTableTest, TheEnvironmentComesFirstAndTheFlagWins) {
  Values v;
  FlagTable t = Table(&v);
  ASSERT_EQ(ParseArgs(t, {}, {{"PROG_STATES", "50"}, {"PROG_SERVER", "a:1,b:2"}}).action,
            Action::kRun);
  EXPECT_EQ(v.states, 50);
  EXPECT_EQ(v.servers, (std::vector<std::string>{"a:1", "b:2"}));
  Values w;
  FlagTable u = Table(&w);
  ASSERT_EQ(ParseArgs(u, {"--states", "60", "--server", "c:3"},
                      {{"PROG_STATES", "50"}, {"PROG_SERVER", "a:1"}})
                .action,
            Action::kRun);
  EXPECT_EQ(w.states, 60);
  EXPECT_EQ(w.servers, std::vector<std::string>{"c:3"});
  Values x;
  FlagTable bad = Table(&x);
  const auto r = ParseArgs(bad, {}, {{"PROG_STATES", "many"}});
  EXPECT_EQ(r.error, "PROG_STATES: not an integer: 'many'");
}

TEST(FlagTableTest, HelpShowsEveryFlagWithTypeDefaultAndVariable) {
  Values v;
  const FlagTable t = Table(&v);
  const std::string h = t.Help();
  EXPECT_EQ(h.rfind("Usage: prog [flags] [NAME]\n", 0), 0u) << h;
  for (const Flag& f : t.flags()) EXPECT_NE(h.find(f.name), std::string::npos) << f.name;
  EXPECT_NE(h.find("--states N\n      states (integer in [3, 500]; default: 30; environment: "
                   "PROG_STATES)"),
            std::string::npos)
      << h;
  EXPECT_NE(h.find("--reflection, --no-reflection"), std::string::npos);
  EXPECT_NE(h.find("(number in (0, 3600]; default: 2)"), std::string::npos);
  EXPECT_NE(h.find("(number)"), std::string::npos);  // the unbounded --voxel
  EXPECT_NE(Squash(h).find("default: 127.0.0.1:50051; repeatable; environment: PROG_SERVER"),
            std::string::npos)
      << h;
  EXPECT_NE(h.find("Exit status:\n  0   done\n  1   failed\n  2   a bad flag"), std::string::npos)
      << h;
  EXPECT_NE(h.find("-h, --help"), std::string::npos);
  EXPECT_NE(h.find("--version"), std::string::npos);
}

TEST(FlagTableTest, CommandsHandTheRestOver) {
  std::string command;
  std::vector<std::string> rest;
  bool all = false;
  FlagTable t("tool", "Has commands.");
  t.Commands({{"plan", "plan"}, {"health", "ask"}}, &command, &rest);
  t.Switch("--all", &all, "everything");
  ASSERT_EQ(ParseArgs(t, {"--all", "plan", "--goal", "1,2,3", "--help"}).action, Action::kRun);
  EXPECT_TRUE(all);
  EXPECT_EQ(command, "plan");
  EXPECT_EQ(rest, (std::vector<std::string>{"--goal", "1,2,3", "--help"}));  // the command's
  EXPECT_EQ(ParseArgs(t, {"frob"}).error, "'frob': unknown command (plan, health)");
  EXPECT_NE(t.Help().find("Commands:\n  plan"), std::string::npos);
  const std::string nested = t.Help(true);
  EXPECT_NE(nested.find("\ntool options:\n"), std::string::npos) << nested;
  EXPECT_NE(nested.find("\ntool exit status:\n"), std::string::npos);
}

TEST(FlagTableTest, UsageErrorsPointToHelp) {
  FlagTable t("aquavis plan", "Plans.");
  EXPECT_EQ(t.UsageErrorLine("--frob: unknown flag"),
            "aquavis plan: --frob: unknown flag (see aquavis plan --help)");
}

TEST(FlagTableTest, NumbersReadBackExactly) {
  for (double x : {0.1, 30.0, 3600.0, 1e-6, 2.5, -7.0, 1.0 / 3.0}) {
    EXPECT_EQ(std::stod(FormatNumber(x)), x) << FormatNumber(x);
  }
  EXPECT_EQ(FormatNumber(30), "30");
  EXPECT_EQ(FormatNumber(0.1), "0.1");
}

// The man page's include: sections verbatim (roff no-fill, control characters guarded, hyphens
// and backslashes escaped), every variable once with the flag and every program that reads it,
// exit codes per program; --help-man and --man-include parse as actions, and --help-man's text
// has no verbatim section.
TEST(FlagTableTest, TheManIncludeFormatsSectionsEnvironmentAndExitCodes) {
  std::string server, out;
  FlagTable top("tool", "Top.");
  top.Section("Examples", "tool run --server a:1\n.hidden -x\\y");
  top.ExitCode(0, "fine");
  FlagTable run("tool run", "Run.");
  run.String("--server", &server, "ADDR", "a server").Env("TOOL_SERVER").Default("a:1");
  run.ExitCode(3, "refused");
  FlagTable stop("tool stop", "Stop.");
  stop.String("--server", &out, "ADDR", "a server").Env("TOOL_SERVER");
  stop.Section("Examples", "tool stop");
  top.Nested({&run, &stop});
  const std::string inc = top.ManInclude();
  EXPECT_NE(inc.find("[EXAMPLES]\n.nf\ntool run \\-\\-server a:1\n\\&.hidden \\-x\\ey\n.fi\n"
                     ".PP\n.B tool stop\n.nf\ntool stop\n.fi\n"),
            std::string::npos)
      << inc;
  const std::size_t codes = inc.find("[EXIT STATUS]\n.TP\n.B 0\nfine\n");
  ASSERT_NE(codes, std::string::npos) << inc;
  EXPECT_LT(inc.find(".PP\n.B tool run\n.TP\n.B 2\n", codes),
            inc.find(".TP\n.B 3\nrefused\n", codes))
      << inc;
  EXPECT_NE(inc.find(".TP\n.B 3\nrefused\n", codes), std::string::npos) << inc;
  EXPECT_NE(inc.find(".TP\n.B TOOL_SERVER\na server (\\-\\-server of tool run and tool stop; "
                     "default: a:1)\n"),
            std::string::npos)
      << inc;
  EXPECT_EQ(inc.find("TOOL_SERVER", inc.find("TOOL_SERVER") + 1), std::string::npos) << inc;
  EXPECT_EQ(top.Parse({"--man-include"}, MapEnvironment({})).action, Action::kManInclude);
  EXPECT_EQ(top.Parse({"--help-man"}, MapEnvironment({})).action, Action::kHelpMan);
  const std::string man_help = top.HelpAll(false);
  EXPECT_EQ(man_help.find("Examples"), std::string::npos) << man_help;
  EXPECT_EQ(man_help.find("Exit status"), std::string::npos) << man_help;
  EXPECT_NE(man_help.find("tool run options:"), std::string::npos) << man_help;
  EXPECT_NE(top.HelpAll().find("tool stop examples:"), std::string::npos);
  FlagTable bare("bare", "Nothing.");
  EXPECT_NE(bare.ManInclude().find("[ENVIRONMENT]\nbare reads no environment variable"),
            std::string::npos);
}

TEST(BuildInfoTest, VersionTextNamesTheBuildAndTheLibraries) {
  const std::string v = VersionText("prog");
  EXPECT_EQ(v.rfind(std::string("prog ") + GetBuildInfo().version + "\n", 0), 0u) << v;
  for (const char* lib : {"gRPC ", "protobuf ", "Ipopt ", "FCL ", "PCL "}) {
    EXPECT_NE(v.find(lib), std::string::npos) << lib;
  }
  const std::string revision = GetBuildInfo().revision;
  EXPECT_FALSE(revision.empty());
  EXPECT_EQ(VersionTag(), revision == "unknown"
                              ? std::string(GetBuildInfo().version)
                              : std::string(GetBuildInfo().version) + "+" + revision);
}

}  // namespace
}  // namespace aquavis::program
