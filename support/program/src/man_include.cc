// FlagTable::ManInclude: the parts of a man page that help2man cannot make well from --help.
// help2man joins the lines of a section into one paragraph, so the examples ran together; here
// each Section() is roff no-fill text (.nf/.fi), and ENVIRONMENT is made from the flag tables, so
// that it lists exactly the variables the parser reads.
#include <algorithm>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "aquavis/program/flag_table.h"

namespace aquavis::program {
namespace {

// Text made safe for roff: backslashes and hyphens escaped (options print as ASCII minus), a
// line that starts with a control character ('.' or '\'') guarded by \&.
std::string Roff(const std::string& text) {
  std::string out;
  bool line_start = true;
  for (char c : text) {
    if (line_start && (c == '.' || c == '\'')) out += "\\&";
    if (c == '\\') {
      out += "\\e";
    } else if (c == '-') {
      out += "\\-";
    } else {
      out += c;
    }
    line_start = c == '\n';
  }
  return out;
}

std::string Upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return s;
}

// One variable of ENVIRONMENT: the first flag that reads it, and every program that has it.
struct Variable {
  const Flag* flag;
  std::vector<std::string> programs;
};

std::string EnvironmentEntry(const std::string& name, const Variable& v) {
  std::string where;
  for (std::size_t i = 0; i < v.programs.size(); ++i) {
    where += (i == 0 ? "" : i + 1 == v.programs.size() ? " and " : ", ") + v.programs[i];
  }
  std::string facts = v.flag->name + " of " + where;
  if (!v.flag->type.empty()) facts += "; " + v.flag->type;
  if (!v.flag->default_text.empty()) facts += "; default: " + v.flag->default_text;
  return ".TP\n.B " + Roff(name) + "\n" + Roff(v.flag->help + " (" + facts + ")") + "\n";
}

}  // namespace

std::string FlagTable::ManInclude() const {
  std::vector<const FlagTable*> tables = {this};
  tables.insert(tables.end(), nested_.begin(), nested_.end());
  // Sections by title, in order of first appearance; a nested table's under its program's name.
  std::vector<std::pair<std::string, std::string>> sections;
  auto section = [&](const std::string& title) -> std::string& {
    for (auto& [t, text] : sections) {
      if (t == title) return text;
    }
    return sections.emplace_back(title, "").second;
  };
  std::vector<std::pair<std::string, Variable>> variables;  // in table order
  std::string environment_text;
  for (const FlagTable* t : tables) {
    const std::string label = t == this ? "" : ".PP\n.B " + Roff(t->program_) + "\n";
    for (const auto& [title, text] : t->sections_) {
      if (Upper(title) == "ENVIRONMENT") {
        environment_text += label + ".PP\n.nf\n" + Roff(text) + "\n.fi\n";
        continue;
      }
      section(Upper(title)) += label + ".nf\n" + Roff(text) + "\n.fi\n";
    }
    std::string& codes = section("EXIT STATUS");
    if (!t->exit_codes_.empty()) codes += label;
    for (const auto& [code, meaning] : t->exit_codes_) {
      codes += ".TP\n.B " + std::to_string(code) + "\n" + Roff(meaning) + "\n";
    }
    for (const Flag& f : t->flags_) {
      if (f.env.empty()) continue;
      auto it = std::find_if(variables.begin(), variables.end(),
                             [&](const auto& v) { return v.first == f.env; });
      if (it == variables.end()) it = variables.insert(variables.end(), {f.env, {&f, {}}});
      it->second.programs.push_back(t->program_);
    }
  }
  std::ostringstream out;
  for (const auto& [title, text] : sections) out << "[" << title << "]\n" << text << "\n";
  out << "[ENVIRONMENT]\n";
  if (variables.empty() && environment_text.empty()) {
    out << Roff(program_)
        << " reads no environment variable of its own: every setting is a flag.\n";
  } else {
    if (!variables.empty()) {
      out << "A flag's variable is read first; the flag, where given, overrides it.\n";
    }
    for (const auto& [name, v] : variables) out << EnvironmentEntry(name, v);
    out << environment_text << "\n";
  }
  return out.str();
}

}  // namespace aquavis::program
