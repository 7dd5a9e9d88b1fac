// The sweep half of the sensitivity report (report.h): what one seed's table can claim.
#include <algorithm>
#include <array>
#include <sstream>

#include "report.h"
#include "statistics.h"
#include "writers.h"

namespace aquavis::sim::experiments {
namespace {

std::string DistributionText(const std::vector<int>& v) {
  const CountDistribution d = Distribution(v);
  std::ostringstream s;
  s << d.min << " / " << d.median << " / " << d.max << " (";
  bool first = true;
  for (const auto& [value, n] : d.histogram) {
    s << (first ? "" : ", ") << value << ": " << n;
    first = false;
  }
  s << ")";
  return s.str();
}

// The power table's row: the sweep at `sw.sets` weight sets.
void PowerRow(const Sweep& sw, std::ostream& md) {
  int v_w = 0;
  std::vector<int> agree, undetermined;
  for (const SensitivityResult& r : sw.results) {
    v_w += r.v_w_agrees;
    agree.push_back(r.counts.agree);
    undetermined.push_back(r.counts.undetermined);
  }
  if (sw.results.empty()) return;
  md << "| " << sw.sets << " | " << sw.sets * int(SensitivityEnvironments().size()) << " | " << v_w
     << " of " << sw.seeds.size() << " | " << Distribution(agree).median << " | "
     << Distribution(undetermined).median << " |\n";
}

}  // namespace

std::string SweepSection(const Sweep& sw, const std::string& pics, bool* ok) {
  if (sw.results.empty()) return "";
  if (!WriteSweepCsv(sw, pics + "/sensitivity_sweep.csv")) *ok = false;
  std::vector<int> agree, disagree, undetermined;
  int v_w_all = 0;
  std::array<std::array<std::array<int, 3>, 6>, 3> cells{};  // [k][j][verdict]
  for (const SensitivityResult& r : sw.results) {
    agree.push_back(r.counts.agree);
    disagree.push_back(r.counts.disagree);
    undetermined.push_back(r.counts.undetermined);
    v_w_all += r.v_w_agrees;
    for (int k = 0; k < 3; ++k) {
      for (int j = 0; j < 6; ++j)
        ++cells[std::size_t(k)][std::size_t(j)][int(r.verdicts[std::size_t(k)][std::size_t(j)])];
    }
  }
  std::ostringstream md;
  md << "### Over " << sw.seeds.size() << " seeds (" << sw.seeds.front() << " to "
     << sw.seeds.back() << ")\n\nThe same analysis, " << sw.sets
     << " weight sets per environment, for each seed: what one seed's table says is one draw of "
        "these. Counts of the "
     << 3 * kWeightNames.size() << " signs, min / median / max (value: seeds):\n\n"
     << "| verdict | min / median / max (distribution) |\n|---|---|\n"
     << "| agrees | " << DistributionText(agree) << " |\n| disagrees | "
     << DistributionText(disagree) << " |\n| undetermined | " << DistributionText(undetermined)
     << " |\n\n"
     << "All three v_w signs determined and the paper's: **" << v_w_all << " of " << sw.seeds.size()
     << " seeds**.\n\nPer coefficient, seeds where its sign agrees / "
        "disagrees / is undetermined:\n\n| K | t_w | r_w | o_w | d_w | a_w | v_w |\n"
        "|---|---|---|---|---|---|---|\n";
  for (int k = 0; k < 3; ++k) {
    md << "| " << kResponseNames[std::size_t(k)] << " |";
    for (int j = 0; j < 6; ++j) {
      const auto& c = cells[std::size_t(k)][std::size_t(j)];
      md << " " << c[0] << " / " << c[1] << " / " << c[2] << " |";
    }
    md << "\n";
  }
  md << "\nEvery seed's coefficients: [sensitivity_sweep.csv](experiments/sensitivity_sweep.csv)."
        "\n\n";
  return md.str();
}

std::string PowerSection(const std::vector<Sweep>& fewer, const Sweep& at_sets) {
  std::ostringstream md;
  md << "### How many weight sets\n\nThe v_w row determined (all three v_w signs |t| >= " << kSignT
     << " and the paper's) over the same " << at_sets.seeds.size()
     << " seeds, by the number of weight sets per environment:\n\n"
     << "| sets per environment | runs | v_w row determined and the paper's | agree (median) | "
        "undetermined (median) |\n|---|---|---|---|---|\n";
  for (const Sweep& sw : fewer) PowerRow(sw, md);
  PowerRow(at_sets, md);
  md << "\nThe table and the sweep above use " << at_sets.sets
     << " weight sets per environment. A count at which the v_w row is determined in fewer than "
        "all seeds cannot support the paper's v_w claim from one table; more sets shrink every "
        "standard error by about the square root of their ratio and turn more of the small "
        "coefficients from undetermined to determined.\n\n";
  return md.str();
}

}  // namespace aquavis::sim::experiments
