// The bash completion of a subcommand program, generated from its flag tables (so it cannot drift
// from what is parsed). `aquavis completion bash` prints it; the build installs it as
// share/bash-completion/completions/aquavis.
#pragma once

#include <string>
#include <vector>

#include "aquavis/program/flag_table.h"

namespace aquavis::cli {

struct CompletionCommand {
  std::string name;
  std::vector<program::Flag> flags;
};

/// A bash script defining _PROGRAM and `complete -F _PROGRAM PROGRAM`: commands at the first word,
/// then the command's flags; after a flag whose value names a file or directory, file names.
std::string BashCompletion(const std::string& program,
                           const std::vector<CompletionCommand>& commands);

}  // namespace aquavis::cli
