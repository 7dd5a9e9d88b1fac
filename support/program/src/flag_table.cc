#include "aquavis/program/flag_table.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <set>
#include <sstream>

#include "aquavis/program/build_info.h"

namespace aquavis::program {
namespace {

bool ParseLong(const std::string& v, long* out) {
  char* end = nullptr;
  errno = 0;
  const long x = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno != 0) return false;
  *out = x;
  return true;
}

bool ParseDouble(const std::string& v, double* out) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !std::isfinite(x)) return false;
  *out = x;
  return true;
}

// "integer in [2, 10000]"; "integer >= 2" when hi is LONG_MAX; "integer" when the range is all of
// int (the value is passed on for someone else to check).
std::string IntRange(long lo, long hi) {
  if (lo <= std::numeric_limits<int>::min() && hi >= std::numeric_limits<int>::max()) {
    return "integer";
  }
  if (hi == std::numeric_limits<long>::max()) return "integer >= " + std::to_string(lo);
  return "integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}

// "number in (0, 3600]"; "number > 0" when hi is infinite; "number" when both are.
std::string NumberRange(double lo, double hi, bool lo_open) {
  if (std::isinf(lo) && std::isinf(hi)) return "number";
  if (std::isinf(hi)) return std::string("number ") + (lo_open ? "> " : ">= ") + FormatNumber(lo);
  return std::string("number in ") + (lo_open ? "(" : "[") + FormatNumber(lo) + ", " +
         FormatNumber(hi) + "]";
}

std::string CheckLong(const std::string& v, long lo, long hi, long* out) {
  long x = 0;
  if (!ParseLong(v, &x)) return "not an integer: '" + v + "'";
  if (x < lo || x > hi) {
    const std::string range = IntRange(lo, hi);
    return (range == "integer" ? "out of range" : "must be an " + range) + ", got " + v;
  }
  *out = x;
  return "";
}

std::string CheckDouble(const std::string& v, double lo, double hi, bool lo_open, double* out) {
  double x = 0;
  if (!ParseDouble(v, &x)) return "not a number: '" + v + "'";
  if ((lo_open ? x <= lo : x < lo) || x > hi) {
    return "must be a " + NumberRange(lo, hi, lo_open) + ", got " + v;
  }
  *out = x;
  return "";
}

std::string CheckBool(const std::string& v, bool* out) {
  if (v == "1" || v == "true" || v == "yes" || v == "on") return *out = true, "";
  if (v == "0" || v == "false" || v == "no" || v == "off") return *out = false, "";
  return "must be true or false, got '" + v + "'";
}

// Word-wraps `text` at 78 columns with `indent` spaces before every line.
std::string Wrap(const std::string& text, int indent) {
  std::string out, line;
  std::stringstream words(text);
  std::string w;
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  while (words >> w) {
    if (!line.empty() && line.size() + 1 + w.size() + pad.size() > 78) {
      out += pad + line + "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + w;
  }
  if (!line.empty()) out += pad + line + "\n";
  return out;
}

}  // namespace

std::string FormatNumber(double x) {
  char buf[32];
  if (std::isfinite(x) && x == std::floor(x) && std::abs(x) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", x);
    return buf;
  }
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

Environment ProcessEnvironment() {
  return [](const std::string& v) -> std::optional<std::string> {
    const char* s = std::getenv(v.c_str());
    if (s == nullptr) return std::nullopt;
    return std::string(s);
  };
}

Environment MapEnvironment(std::map<std::string, std::string> variables) {
  return [vars = std::move(variables)](const std::string& v) -> std::optional<std::string> {
    auto it = vars.find(v);
    if (it == vars.end()) return std::nullopt;
    return it->second;
  };
}

FlagTable::FlagTable(std::string program, std::string summary)
    : program_(std::move(program)), summary_(std::move(summary)) {
  // Handled by Parse itself; in the table so that help, completion and the parser see them.
  AddFlag({"--help", "", "", "print this help and exit", "", "", false, false, nullptr, {}});
  AddFlag({"--version",
           "",
           "",
           "print the version and the libraries built with, and exit",
           "",
           "",
           false,
           false,
           nullptr,
           {}});
  ExitCode(kUsageError, "a bad flag, value or argument (one line on stderr names it)");
}

Flag& FlagTable::AddFlag(Flag flag) {
  // --help and --version stay last in the help.
  const auto end = flags_.size() >= 2 ? flags_.end() - 2 : flags_.end();
  return *flags_.insert(flags_.size() >= 2 ? end : flags_.end(), std::move(flag));
}

Flag& FlagTable::Switch(const std::string& name, bool* out, const std::string& help) {
  return Custom(name, "", "", help, [out](const std::string&) {
    *out = true;
    return std::string();
  });
}

Flag& FlagTable::Bool(const std::string& name, bool* out, const std::string& help) {
  Flag& f =
      Custom(name, "", "boolean", help, [out](const std::string& v) { return CheckBool(v, out); });
  f.negatable = true;
  f.default_text = *out ? "true" : "false";
  return f;
}

Flag& FlagTable::String(const std::string& name, std::string* out, const std::string& value_name,
                        const std::string& help) {
  Flag& f = Custom(name, value_name, "", help, [out](const std::string& v) {
    *out = v;
    return std::string();
  });
  f.default_text = *out;
  return f;
}

Flag& FlagTable::String(const std::string& name, std::optional<std::string>* out,
                        const std::string& value_name, const std::string& help) {
  return Custom(name, value_name, "", help, [out](const std::string& v) {
    *out = v;
    return std::string();
  });
}

Flag& FlagTable::Strings(const std::string& name, std::vector<std::string>* out,
                         const std::string& value_name, const std::string& help) {
  auto given = std::make_shared<bool>(false);
  Flag& f = Custom(name, value_name, "", help, [out, given](const std::string& v) {
    if (!*given) out->clear();  // the first value replaces the default
    *given = true;
    out->push_back(v);
    return std::string();
  });
  f.repeatable = true;
  std::string d;
  for (const std::string& s : *out) d += (d.empty() ? "" : " ") + s;
  f.default_text = d;
  return f;
}

Flag& FlagTable::List(const std::string& name, std::vector<std::string>* out,
                      const std::vector<std::string>& allowed, const std::string& value_name,
                      const std::string& help) {
  std::string choices;
  for (const std::string& a : allowed) choices += (choices.empty() ? "" : ", ") + a;
  const std::string type =
      allowed.empty() ? "comma-separated list" : "comma-separated list of " + choices;
  Flag& f = Custom(name, value_name, type, help, [=](const std::string& v) {
    std::vector<std::string> items;
    std::stringstream ss(v);
    std::string item;
    while (std::getline(ss, item, ',')) {
      if (item.empty()) return "empty item in '" + v + "'";
      if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), item) == allowed.end()) {
        return std::string("'").append(item).append("' is not one of ").append(choices);
      }
      items.push_back(item);
    }
    if (items.empty()) return std::string("needs at least one item");
    *out = items;
    return std::string();
  });
  std::string d;
  for (const std::string& s : *out) d += (d.empty() ? "" : ",") + s;
  f.default_text = d;
  f.choices = allowed;
  return f;
}

Flag& FlagTable::Int(const std::string& name, long* out, long lo, long hi,
                     const std::string& value_name, const std::string& help) {
  Flag& f = Custom(name, value_name, IntRange(lo, hi), help,
                   [out, lo, hi](const std::string& v) { return CheckLong(v, lo, hi, out); });
  f.default_text = std::to_string(*out);
  return f;
}

Flag& FlagTable::Int(const std::string& name, int* out, long lo, long hi,
                     const std::string& value_name, const std::string& help) {
  Flag& f = Custom(name, value_name, IntRange(lo, hi), help, [out, lo, hi](const std::string& v) {
    long x = 0;
    std::string e = CheckLong(v, lo, hi, &x);
    if (e.empty()) *out = static_cast<int>(x);
    return e;
  });
  f.default_text = std::to_string(*out);
  return f;
}

Flag& FlagTable::Int(const std::string& name, std::optional<long>* out, long lo, long hi,
                     const std::string& value_name, const std::string& help) {
  return Custom(name, value_name, IntRange(lo, hi), help, [out, lo, hi](const std::string& v) {
    long x = 0;
    std::string e = CheckLong(v, lo, hi, &x);
    if (e.empty()) *out = x;
    return e;
  });
}

Flag& FlagTable::Number(const std::string& name, double* out, double lo, double hi, bool lo_open,
                        const std::string& value_name, const std::string& help) {
  Flag& f = Custom(name, value_name, NumberRange(lo, hi, lo_open), help,
                   [=](const std::string& v) { return CheckDouble(v, lo, hi, lo_open, out); });
  f.default_text = FormatNumber(*out);
  return f;
}

Flag& FlagTable::Number(const std::string& name, std::optional<double>* out, double lo, double hi,
                        bool lo_open, const std::string& value_name, const std::string& help) {
  return Custom(name, value_name, NumberRange(lo, hi, lo_open), help, [=](const std::string& v) {
    double x = 0;
    std::string e = CheckDouble(v, lo, hi, lo_open, &x);
    if (e.empty()) *out = x;
    return e;
  });
}

Flag& FlagTable::Custom(const std::string& name, const std::string& value_name,
                        const std::string& type, const std::string& help, Setter set) {
  return AddFlag({name, value_name, type, help, "", "", false, false, std::move(set), {}});
}

void FlagTable::SetEnv(const std::string& name, const std::string& variable) {
  for (Flag& f : flags_) {
    if (f.name == name) f.env = variable;
  }
}

void FlagTable::Positional(const std::string& name, std::string* out, const std::string& help,
                           bool required) {
  positionals_.push_back({name, help, out, required});
}

void FlagTable::Rest(const std::string& name, std::vector<std::string>* out,
                     const std::string& help) {
  rest_name_ = name;
  rest_help_ = help;
  rest_ = out;
}

void FlagTable::Commands(std::vector<std::pair<std::string, std::string>> commands,
                         std::string* command, std::vector<std::string>* rest) {
  commands_ = std::move(commands);
  command_ = command;
  command_rest_ = rest;
}

void FlagTable::ExitCode(int code, const std::string& meaning) {
  for (auto& e : exit_codes_) {
    if (e.first == code) {
      e.second = meaning;
      return;
    }
  }
  exit_codes_.emplace_back(code, meaning);
  std::sort(exit_codes_.begin(), exit_codes_.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
}

void FlagTable::Section(const std::string& title, const std::string& text) {
  sections_.emplace_back(title, text);
}

const Flag* FlagTable::Find(const std::string& name, bool* negated) const {
  *negated = false;
  if (name == "-h") return Find("--help", negated);
  for (const Flag& f : flags_) {
    if (f.name == name) return &f;
    if (f.negatable && name == "--no-" + f.name.substr(2)) {
      *negated = true;
      return &f;
    }
  }
  return nullptr;
}

namespace {

struct Given {
  const Flag* flag;
  std::string value;
};

FlagTable::Result Error(std::string message) {
  return {FlagTable::Action::kError, std::move(message)};
}

std::vector<std::string> SplitCommas(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

}  // namespace

struct FlagTable::Scanned {
  std::vector<Given> given;
  std::vector<std::string> positional;
  bool help = false, version = false, list = false, help_man = false, man_include = false;
};

// Phase 1: names and arity only; nothing is stored yet. A subcommand's name ends the scan.
FlagTable::Result FlagTable::Scan(const std::vector<std::string>& args, Scanned* out) const {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--") {
      out->positional.insert(out->positional.end(), args.begin() + static_cast<long>(i) + 1,
                             args.end());
      break;
    }
    if (a.size() < 2 || a[0] != '-') {
      if (command_ == nullptr) {
        out->positional.push_back(a);
        continue;
      }
      bool known = false;
      std::string names;
      for (const auto& c : commands_) {
        known = known || c.first == a;
        names += names.empty() ? "" : ", ";
        names += c.first;
      }
      if (!known) {
        return Error(std::string("'").append(a).append("': unknown command (").append(names) + ")");
      }
      *command_ = a;
      command_rest_->assign(args.begin() + static_cast<long>(i) + 1, args.end());
      break;
    }
    const std::size_t eq = a.find('=');
    const std::string name = a.substr(0, eq);
    const bool has_value = eq != std::string::npos;
    if (name == "--list-flags" || name == "--help-man" || name == "--man-include") {
      out->list = out->list || name == "--list-flags";
      out->help_man = out->help_man || name == "--help-man";
      out->man_include = out->man_include || name == "--man-include";
      continue;
    }
    bool negated = false;
    const Flag* f = Find(name, &negated);
    if (f == nullptr) return Error(name + ": unknown flag");
    const bool takes_value = !f->value_name.empty();
    if (has_value && (!takes_value && !f->negatable)) return Error(name + ": takes no value");
    if (has_value && negated) return Error(name + ": takes no value");
    std::string value = has_value ? a.substr(eq + 1) : (negated ? "false" : "true");
    if (takes_value && !has_value) {
      if (i + 1 >= args.size()) return Error(name + ": needs a value (" + f->value_name + ")");
      value = args[++i];
    }
    out->help = out->help || f->name == "--help";
    out->version = out->version || f->name == "--version";
    out->given.push_back({f, value});
  }
  return {};
}

// Phases 2 to 4: repeats refused, the environment for flags not on the command line, then the
// command line's values.
FlagTable::Result FlagTable::Store(const Scanned& scanned, const Environment& env) const {
  std::set<const Flag*> seen;
  for (const Given& g : scanned.given) {
    if (!seen.insert(g.flag).second && !g.flag->repeatable) {
      return Error(g.flag->name + ": given more than once");
    }
  }
  for (const Flag& f : flags_) {
    if (f.env.empty() || seen.count(&f) > 0) continue;
    const std::optional<std::string> v = env(f.env);
    if (!v) continue;
    for (const std::string& part : f.repeatable ? SplitCommas(*v) : std::vector{*v}) {
      if (std::string e = f.set(part); !e.empty()) return Error(f.env + ": " + e);
    }
  }
  for (const Given& g : scanned.given) {
    if (std::string e = g.flag->set(g.value); !e.empty()) return Error(g.flag->name + ": " + e);
  }
  return {};
}

// Phase 5: the positional arguments, then the rest.
FlagTable::Result FlagTable::StorePositionals(const std::vector<std::string>& positional) const {
  std::size_t k = 0;
  for (const PositionalArg& p : positionals_) {
    if (k < positional.size()) {
      *p.out = positional[k++];
    } else if (p.required) {
      return Error(p.name + ": missing (" + p.help + ")");
    }
  }
  if (k < positional.size()) {
    if (rest_ == nullptr) return Error("'" + positional[k] + "': unexpected argument");
    rest_->assign(positional.begin() + static_cast<long>(k), positional.end());
  }
  return {};
}

FlagTable::Result FlagTable::Parse(const std::vector<std::string>& args,
                                   const Environment& env) const {
  Scanned scanned;
  if (Result r = Scan(args, &scanned); r.action == Action::kError) return r;
  if (scanned.list) return {Action::kList, ""};
  if (scanned.help_man) return {Action::kHelpMan, ""};
  if (scanned.man_include) return {Action::kManInclude, ""};
  if (scanned.help) return {Action::kHelp, ""};
  if (scanned.version) return {Action::kVersion, ""};
  if (Result r = Store(scanned, env); r.action == Action::kError) return r;
  return StorePositionals(scanned.positional);
}

std::string FlagTable::HelpAll(bool sections) const {
  std::string text = Help(false, sections);
  for (const FlagTable* t : nested_) text += "\n" + t->Help(true, sections);
  return text;
}

std::string FlagTable::Help(bool nested, bool sections) const {
  // Nested (a subcommand inside its parent's --help-all): every heading names the program, so
  // that help2man makes each its own section of the parent's man page.
  const std::string prefix = nested ? program_ + " " : "";
  auto heading = [&](const std::string& title) {
    std::string t = title;
    if (nested) t[0] = static_cast<char>(std::tolower(t[0]));
    return "\n" + prefix + t + ":\n";
  };
  std::string u =
      std::string(nested ? program_ + ":\n  usage: " : "Usage: ") + program_ + " [flags]";
  for (const PositionalArg& p : positionals_) u += p.required ? " " + p.name : " [" + p.name + "]";
  if (rest_ != nullptr) u += " [" + rest_name_ + "...]";
  if (command_ != nullptr) u += " COMMAND [command flags]";
  u += "\n" + Wrap(summary_, nested ? 2 : 0);
  // "  left    right", the right column wrapped under itself.
  auto two_columns = [](const std::string& left, const std::string& right, std::size_t width = 20) {
    std::string line = "  " + left;
    line += line.size() < width ? std::string(width - line.size(), ' ') : std::string("  ");
    const std::string wrapped = Wrap(right, static_cast<int>(line.size()));
    return line + wrapped.substr(std::min(wrapped.size(), line.size()));
  };
  if (!commands_.empty()) {
    u += heading("Commands");
    for (const auto& c : commands_) u += two_columns(c.first, c.second);
  }
  if (!positionals_.empty() || rest_ != nullptr) {
    u += heading("Arguments");
    for (const PositionalArg& p : positionals_) u += two_columns(p.name, p.help);
    if (rest_ != nullptr) u += two_columns(rest_name_ + "...", rest_help_);
  }
  u += heading("Options");
  for (const Flag& f : flags_) {
    std::string head = "  " + std::string(f.name == "--help" ? "-h, " : "") + f.name;
    if (f.negatable) head += ", --no-" + f.name.substr(2);
    if (!f.value_name.empty()) head += " " + f.value_name;
    std::string detail = f.help;
    std::vector<std::string> facts;
    if (!f.type.empty()) facts.push_back(f.type);
    if (!f.default_text.empty()) facts.push_back("default: " + f.default_text);
    if (f.repeatable) facts.push_back("repeatable");
    if (!f.env.empty()) facts.push_back("environment: " + f.env);
    for (std::size_t i = 0; i < facts.size(); ++i) {
      detail += (i == 0 ? " (" : "; ") + facts[i] + (i + 1 == facts.size() ? ")" : "");
    }
    u += head + "\n" + Wrap(detail, 6);
  }
  for (const auto& [title, text] : sections_) {
    if (!sections) break;
    u += heading(title);
    std::stringstream paragraphs(text);
    std::string line;
    while (std::getline(paragraphs, line)) u += "  " + line + "\n";  // as written: examples
  }
  if (!sections) return u;  // the man page has them from ManInclude()
  u += heading("Exit status");
  for (const auto& [code, meaning] : exit_codes_)
    u += two_columns(std::to_string(code), meaning, 6);
  return u;
}

std::string FlagTable::UsageErrorLine(const std::string& message) const {
  return program_ + ": " + message + " (see " + program_ + " --help)";
}

void FlagTable::Fail(const std::string& message) const {
  std::fprintf(stderr, "%s\n", UsageErrorLine(message).c_str());
  std::exit(kUsageError);
}

void FlagTable::ParseOrExit(int argc, char** argv, int first) const {
  const std::vector<std::string> args(argv + first, argv + argc);
  const Result r = Parse(args, ProcessEnvironment());
  switch (r.action) {
    case Action::kRun:
      return;
    case Action::kHelp:
      std::fputs(Help().c_str(), stdout);
      std::exit(0);
    case Action::kList:
      for (const Flag& f : flags_) {
        std::string choices;
        for (const std::string& c : f.choices) choices += (choices.empty() ? " " : ",") + c;
        std::printf("%s %s%s\n", f.name.c_str(), f.value_name.c_str(), choices.c_str());
      }
      std::exit(0);
    case Action::kVersion:
      std::fputs(VersionText(program_).c_str(), stdout);
      std::exit(0);
    case Action::kHelpMan:
      std::fputs(HelpAll(false).c_str(), stdout);
      std::exit(0);
    case Action::kManInclude:
      std::fputs(ManInclude().c_str(), stdout);
      std::exit(0);
    case Action::kError:
      Fail(r.error);
  }
}

}  // namespace aquavis::program
