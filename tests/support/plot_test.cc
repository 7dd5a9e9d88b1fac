// aquavis::plot alone: ticks at 1-2-5 steps inside the range, labels with the decimals their step
// needs, escaping, and a figure's data -> pixel map.
#include <gtest/gtest.h>

#include "aquavis/plot/figure.h"

namespace aquavis::plot {
namespace {

TEST(PlotTest, TicksAreOneTwoFiveStepsInsideTheRange) {
  EXPECT_EQ(Ticks(-1.3, 13.2), (std::vector<double>{0, 2, 4, 6, 8, 10, 12}));
  EXPECT_EQ(Ticks(0, 1), (std::vector<double>{0, 0.2, 0.4, 0.6000000000000001, 0.8, 1}));
  EXPECT_EQ(Ticks(0, 2.5, 6, true), (std::vector<double>{0, 1, 2}));
  EXPECT_EQ(Ticks(-0.5, 29.5, 8, true), (std::vector<double>{0, 5, 10, 15, 20, 25}));
  EXPECT_TRUE(Ticks(1, 1).empty());
  EXPECT_EQ(TickLabel(0.6000000000000001, 0.2), "0.6");
  EXPECT_EQ(TickLabel(-1.25, 0.25), "-1.25");
  EXPECT_EQ(TickLabel(12, 2), "12");
  EXPECT_EQ(Escape("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;");
}

TEST(PlotTest, AMapHasOneScaleAndYGrowsUpwards) {
  Figure f = Figure::Map({"t"}, {-1, 3, "x (m)"}, {0, 2, "y (m)"}, 50);
  EXPECT_DOUBLE_EQ(f.X(0) - f.X(-1), 50);
  EXPECT_DOUBLE_EQ(f.Y(0) - f.Y(1), 50);
  f.Legend(Figure::Swatch::kLine, "red", "a <line>");
  f.ScaleBar(1);
  const std::string svg = f.Svg();
  EXPECT_NE(svg.find("data-label=\"a &lt;line&gt;\""), std::string::npos);
  EXPECT_NE(svg.find("class=\"scale-bar\" data-metres=\"1\""), std::string::npos);
  EXPECT_NE(svg.find(">x (m)</text>"), std::string::npos);
}

}  // namespace
}  // namespace aquavis::plot
