#include "aquavis/load/process_sampler.h"

#include <dirent.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <string>

namespace aquavis::load {
namespace {

bool Read(int pid, const std::string& role, ProcessSample* s) {
  const std::string dir = "/proc/" + std::to_string(pid);
  std::ifstream status(dir + "/status");
  std::ifstream stat(dir + "/stat");
  if (!status || !stat) return false;
  s->pid = pid;
  s->role = role;
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) s->rss_kb = std::stol(line.substr(6));
  }
  // /proc/PID/stat: "pid (comm) state ...": utime and stime are fields 14 and 15; the command
  // name may hold spaces and parentheses, so count from the last ')'.
  std::string all((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const std::size_t close = all.rfind(')');
  if (close == std::string::npos) return false;
  std::istringstream rest(all.substr(close + 2));
  std::string field;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::stoull(field);
    if (i == 15) stime = std::stoull(field);
  }
  s->cpu = double(utime + stime) / double(::sysconf(_SC_CLK_TCK));
  return true;
}

std::vector<int> Children(int pid) {
  std::vector<int> out;
  const std::string tasks = "/proc/" + std::to_string(pid) + "/task";
  DIR* d = ::opendir(tasks.c_str());
  if (d == nullptr) return out;
  while (const dirent* e = ::readdir(d)) {
    if (e->d_name[0] == '.') continue;
    std::ifstream in(tasks + "/" + e->d_name + "/children");
    for (int c; in >> c;) out.push_back(c);
  }
  ::closedir(d);
  return out;
}

}  // namespace

std::vector<ProcessSample> SampleProcesses(const std::vector<int>& pids, double time,
                                           long completed) {
  std::vector<ProcessSample> out;
  for (int pid : pids) {
    ProcessSample s;
    if (Read(pid, "server", &s)) out.push_back(s);
    for (int child : Children(pid)) {
      if (Read(child, "worker", &s)) out.push_back(s);
    }
  }
  for (ProcessSample& s : out) s.time = time, s.completed = completed;
  return out;
}

}  // namespace aquavis::load
