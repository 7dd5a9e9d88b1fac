// aquavis::program — the command-line conventions every AquaVis program shares.
//
// One FlagTable per program (or subcommand) is the single source of its command line: parsing,
// `--help`, `--version`, the bash completion and every error message are all made from it, so
// the help cannot drift from what is parsed. Conventions (docs: README "Command-line programs"):
//   * long flags only, `--name VALUE` or `--name=VALUE`; negatable booleans also `--no-name`;
//   * `-h`/`--help` prints the usage, every flag with its type, default, environment variable and
//     the exit codes, then exits 0; `--version` prints the build (build_info.h) and exits 0;
//   * an unknown flag, a missing value or a bad value prints ONE line on stderr that names the flag
//     (or the environment variable) and points to --help, then exits 2 (kUsageError);
//   * a flag's environment variable, where it has one, is read first; the flag overrides it.
// Parsing happens in phases, so that the outcome never depends on the order of the arguments:
// (1) every argument's name and arity (an unknown flag is an error even beside --help); (2) --help
// and --version; (3) environment variables; (4) flag values, left to right; (5) positionals.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace aquavis::program {

/// The exit code of every usage error (bad flag, bad value, bad argument), in every program.
inline constexpr int kUsageError = 2;

/// "" when the value was taken, else the reason it was not ("must be in [2, 10000], got 1").
using Setter = std::function<std::string(const std::string& value)>;

/// One flag, exactly as parsed and as shown by --help.
struct Flag {
  std::string name;          ///< long form with dashes, e.g. "--states"
  std::string value_name;    ///< e.g. "N", "FILE"; empty for a switch (no value)
  std::string type;          ///< e.g. "integer in [2, 10000]"; shown in --help
  std::string help;          ///< one sentence, lower case, no final period
  std::string default_text;  ///< "" = no default shown
  std::string env;           ///< environment variable read before the flags, or ""
  bool repeatable = false;   ///< may be given more than once (each value is passed to the setter)
  bool negatable = false;    ///< a boolean: also --no-NAME, and --NAME=true|false
  Setter set;
  /// The values it takes, when they are a known few (completion offers them; --list-flags lists
  /// them comma-separated as its third column). A List flag's allowed items by default.
  std::vector<std::string> choices;

  Flag& Env(std::string variable) {
    env = std::move(variable);
    return *this;
  }
  Flag& Default(std::string text) {
    default_text = std::move(text);
    return *this;
  }
  Flag& Repeatable() {
    repeatable = true;
    return *this;
  }
  Flag& Choices(std::vector<std::string> values) {
    choices = std::move(values);
    return *this;
  }
};

/// Environment lookup: the value of a variable, or nullopt when it is unset.
using Environment = std::function<std::optional<std::string>(const std::string& variable)>;
/// The process environment (getenv).
Environment ProcessEnvironment();
/// A fixed environment, for tests.
Environment MapEnvironment(std::map<std::string, std::string> variables);

class FlagTable {
 public:
  /// `program` as the user types it ("aquavis plan"); `summary`: one line of what it does.
  FlagTable(std::string program, std::string summary);

  // ---- flags: each binds a variable; the default shown is the variable's value when added ------
  /// --name sets *out = true (a plain switch; a default of false).
  Flag& Switch(const std::string& name, bool* out, const std::string& help);
  /// --name / --no-name / --name=true|false|1|0|yes|no|on|off.
  Flag& Bool(const std::string& name, bool* out, const std::string& help);
  Flag& String(const std::string& name, std::string* out, const std::string& value_name,
               const std::string& help);
  Flag& String(const std::string& name, std::optional<std::string>* out,
               const std::string& value_name, const std::string& help);
  /// Repeatable; each occurrence appends (a value from the environment may be a comma list).
  Flag& Strings(const std::string& name, std::vector<std::string>* out,
                const std::string& value_name, const std::string& help);
  /// A comma-separated list, each item one of `allowed` (any item when `allowed` is empty).
  Flag& List(const std::string& name, std::vector<std::string>* out,
             const std::vector<std::string>& allowed, const std::string& value_name,
             const std::string& help);
  /// A whole number in [lo, hi]; hi = LONG_MAX reads "integer >= lo", [INT_MIN, INT_MAX] (or
  /// wider) reads "integer": a value someone else checks (the server, for a request field).
  Flag& Int(const std::string& name, long* out, long lo, long hi, const std::string& value_name,
            const std::string& help);
  Flag& Int(const std::string& name, int* out, long lo, long hi, const std::string& value_name,
            const std::string& help);
  Flag& Int(const std::string& name, std::optional<long>* out, long lo, long hi,
            const std::string& value_name, const std::string& help);
  /// A finite number in (lo, hi] when lo_open, else [lo, hi]; hi = infinity reads "number > lo",
  /// both infinite "number" (a value someone else checks).
  Flag& Number(const std::string& name, double* out, double lo, double hi, bool lo_open,
               const std::string& value_name, const std::string& help);
  Flag& Number(const std::string& name, std::optional<double>* out, double lo, double hi,
               bool lo_open, const std::string& value_name, const std::string& help);
  /// Any other flag: `set` checks and stores the value. A switch has an empty value_name.
  Flag& Custom(const std::string& name, const std::string& value_name, const std::string& type,
               const std::string& help, Setter set);

  /// Gives an added flag its environment variable (for a table that names them by a rule).
  void SetEnv(const std::string& name, const std::string& variable);

  // ---- positional arguments, in order ---------------------------------------------------------
  void Positional(const std::string& name, std::string* out, const std::string& help,
                  bool required = true);
  /// Zero or more trailing arguments (after the single positionals).
  void Rest(const std::string& name, std::vector<std::string>* out, const std::string& help);
  /// A subcommand program: the first positional must be one of `commands`; it goes to *command and
  /// everything after it to *rest (not parsed here). Flags before it belong to this table. No
  /// command leaves *command empty (the caller decides: e.g. --help-all needs none).
  void Commands(std::vector<std::pair<std::string, std::string>> commands, std::string* command,
                std::vector<std::string>* rest);

  // ---- text of --help ---------------------------------------------------------------------------
  void ExitCode(int code, const std::string& meaning);
  /// Lines under their own heading ("Output", "Examples", ...), printed as written (not wrapped).
  void Section(const std::string& title, const std::string& text);

  /// Tables whose flags, sections and environment belong to this program's man page and
  /// `--help-all` text (a subcommand program's commands). Not owned; they outlive this table.
  void Nested(std::vector<const FlagTable*> tables) { nested_ = std::move(tables); }

  enum class Action { kRun, kHelp, kVersion, kList, kHelpMan, kManInclude, kError };
  struct Result {
    Action action = Action::kRun;
    std::string error;  ///< kError: "<flag or variable>: <reason>"
  };
  /// Parses `args` (without the program name) in the phases described at the top.
  Result Parse(const std::vector<std::string>& args, const Environment& env) const;
  /// Parses argv[first..argc) over the process environment. On --help/--version prints to stdout
  /// and exits 0; on an error prints the one line and exits kUsageError. Returns only to run.
  void ParseOrExit(int argc, char** argv, int first = 1) const;

  /// The text of --help. `nested`: as a section of a parent program's help (`aquavis --help-all`),
  /// every heading prefixed with the program ("aquavis plan options:"). `sections`: with the
  /// Section() blocks and the exit status (the man page takes them from ManInclude() instead).
  std::string Help(bool nested = false, bool sections = true) const;
  /// This table's help followed by every Nested() table's (`aquavis --help-all`).
  std::string HelpAll(bool sections = true) const;
  /// The man page's formatted parts, as a help2man --include file (man_include.cc): each
  /// Section() as its own section, verbatim (EXAMPLES, OUTPUT, SIGNALS, ...), EXIT STATUS, and
  /// ENVIRONMENT:
  /// every flag's environment variable, with the flag it stands for, its type and default, and the
  /// text of a Section("Environment"); Nested() tables' parts under their program's name. The
  /// build runs help2man with `--help-option=--help-man` (HelpAll without sections) and
  /// `--include` of this (`--man-include`); both flags, like --list-flags, are not in --help.
  std::string ManInclude() const;
  /// Every flag the parser knows, in table order (for completion and tests). `--list-flags`
  /// prints them one per line ("NAME VALUE_NAME [CHOICE,CHOICE...]"), for scripts (the build's
  /// bash completion of each program, cmake/completion.sh); it is the one flag not in --help.
  const std::vector<Flag>& flags() const { return flags_; }
  const std::vector<std::pair<std::string, std::string>>& commands() const { return commands_; }
  const std::string& program() const { return program_; }

  /// "PROGRAM: MESSAGE (see PROGRAM --help)" on stderr, then exit(kUsageError).
  [[noreturn]] void Fail(const std::string& message) const;
  /// The same line, returned (for programs that report before they exit).
  std::string UsageErrorLine(const std::string& message) const;

 private:
  struct PositionalArg {
    std::string name, help;
    std::string* out;
    bool required;
  };
  struct Scanned;  // what phase 1 read from the command line (flag_table.cc)
  Flag& AddFlag(Flag flag);
  const Flag* Find(const std::string& name, bool* negated) const;
  Result Scan(const std::vector<std::string>& args, Scanned* out) const;
  Result Store(const Scanned& scanned, const Environment& env) const;
  Result StorePositionals(const std::vector<std::string>& positional) const;

  std::string program_, summary_;
  std::vector<Flag> flags_;
  std::vector<PositionalArg> positionals_;
  std::string rest_name_, rest_help_;
  std::vector<std::string>* rest_ = nullptr;
  std::vector<std::pair<std::string, std::string>> commands_;
  std::string* command_ = nullptr;
  std::vector<std::string>* command_rest_ = nullptr;
  std::vector<std::pair<int, std::string>> exit_codes_;
  std::vector<std::pair<std::string, std::string>> sections_;
  std::vector<const FlagTable*> nested_;
};

/// Shortest text of x that reads back as x ("0.1", "30", "1e-06").
std::string FormatNumber(double x);

}  // namespace aquavis::program
