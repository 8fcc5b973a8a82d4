// Two-dimensional transfer functions (render/transfer_widgets.h): the widgets' closed forms, their
// table and its interpolation, the empty-space visibility they add, their JSON, and what they do
// in the reference ray caster: show a boundary without the material whose value lies on it.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "reference_test_util.h"
#include "render/transfer_widgets.h"
#include "render/volume/tf_presets.h"
#include "render/volume/transfer_tables.h"

using namespace af;
using namespace af::render;
using namespace af::render::reference;
using namespace af::render::reference::test;

namespace {

TransferWidget box(double v0, double v1, double g0, double g1, double rv, double rg, double tau,
                   std::array<double, 3> rgb = {1.0, 0.5, 0.25}) {
  return TransferWidget::box(v0, v1, g0, g1, rv, rg, rgb, tau);
}

TransferWidget triangle(double centre, double halfWidth, double g0, double g1, double tau,
                        std::array<double, 3> rgb = {0.9, 0.9, 0.2}) {
  return TransferWidget::triangle(centre, halfWidth, g0, g1, rgb, tau);
}

TransferWidgets widgetsOf(std::vector<TransferWidget> w) {
  auto r = TransferWidgets::create(std::move(w));
  INFO((r.ok() ? std::string() : r.error().message));
  REQUIRE(r.ok());
  return std::move(r).value();
}

}  // namespace

TEST_CASE("widgets evaluate to their closed forms and add as media do", "[render][widgets]") {
  const TransferWidget b = box(100.0, 200.0, 10.0, 50.0, 20.0, 10.0, 2.0);
  CHECK(b.extinction(150.0, 30.0) == Approx(2.0));           // inside both ramps' plateaus
  CHECK(b.extinction(110.0, 30.0) == Approx(2.0 * 0.5));     // halfway up the value ramp
  CHECK(b.extinction(150.0, 15.0) == Approx(2.0 * 0.5));     // halfway up the gradient ramp
  CHECK(b.extinction(110.0, 45.0) == Approx(2.0 * 0.25));    // both ramps multiply
  CHECK(b.extinction(99.0, 30.0) == 0.0);
  CHECK(b.extinction(150.0, 51.0) == 0.0);

  // Levoy's triangle: full at its centre for any gradient in range, half width growing with |g|.
  const TransferWidget t = triangle(300.0, 40.0, 5.0, 100.0, 1.5);
  CHECK(t.extinction(300.0, 50.0) == Approx(1.5));
  CHECK(t.extinction(310.0, 50.0) == Approx(1.5 * 0.5));  // w(50) = 20: 10 off is halfway out
  CHECK(t.extinction(310.0, 100.0) == Approx(1.5 * 0.75));  // w(100) = 40
  CHECK(t.extinction(321.0, 50.0) == 0.0);
  CHECK(t.extinction(300.0, 4.0) == 0.0);  // below its gradient range: a homogeneous region
  CHECK(t.extinction(300.0, 101.0) == 0.0);

  // Not separable: a product a(v) b(g) would give tau(v1, g1) tau(v2, g2) = tau(v1, g2) tau(v2, g1).
  const double v1 = 300.0, v2 = 315.0, g1 = 30.0, g2 = 90.0;
  CHECK(t.extinction(v1, g1) * t.extinction(v2, g2) > t.extinction(v1, g2) * t.extinction(v2, g1) + 0.1);

  // Two widgets overlapping: extinctions sum, colour is the extinction-weighted mean.
  const TransferWidgets both = widgetsOf({b, box(150.0, 250.0, 0.0, 60.0, 0.0, 0.0, 1.0, {0.0, 0.0, 1.0})});
  const std::array<double, 4> e = both.evaluate(160.0, 30.0);
  CHECK(e[3] == Approx(3.0));
  CHECK(e[0] / e[3] == Approx(2.0 / 3.0));
  CHECK(e[2] / e[3] == Approx((2.0 * 0.25 + 1.0) / 3.0));
  CHECK(both.valueMin() == 100.0);
  CHECK(both.valueMax() == 250.0);
  CHECK(both.gradientMax() == 60.0);
}

TEST_CASE("the widget table holds the exact function at its points and interpolates it within its Lipschitz bound",
          "[render][widgets]") {
  const TransferWidgets w = widgetsOf({box(100.0, 200.0, 10.0, 50.0, 20.0, 10.0, 2.0), triangle(160.0, 30.0, 0.0, 80.0, 1.0)});
  const std::vector<float> table = w.table();
  REQUIRE(table.size() == size_t(TransferWidgets::kTableValues) * TransferWidgets::kTableGradients * 4);
  const double dv = (w.valueMax() - w.valueMin()) / (TransferWidgets::kTableValues - 1);
  const double dg = w.gradientMax() / (TransferWidgets::kTableGradients - 1);
  for (int j = 0; j < TransferWidgets::kTableGradients; j += 17)
    for (int i = 0; i < TransferWidgets::kTableValues; i += 13) {
      const double v = w.valueMin() + dv * i, g = dg * j;
      const auto exact = w.evaluate(v, g);
      const auto looked = w.interpolateTable(table, v, g);
      for (size_t c = 0; c < 4; ++c) CHECK(looked[c] == Approx(exact[c]).margin(1e-5));
    }
  // Between points, only the box alone (the triangle's slope in value is unbounded at |g| -> 0):
  // bilinear interpolation of a function with Lipschitz constants Lv, Lg errs by at most
  // Lv dv + Lg dg (Lv = tau / value ramp, Lg = tau / gradient ramp).
  const TransferWidgets b = widgetsOf({box(100.0, 200.0, 10.0, 50.0, 20.0, 10.0, 2.0)});
  const std::vector<float> bt = b.table();
  const double bdv = (b.valueMax() - b.valueMin()) / (TransferWidgets::kTableValues - 1);
  const double bdg = b.gradientMax() / (TransferWidgets::kTableGradients - 1);
  const double bound = 2.0 / 20.0 * bdv + 2.0 / 10.0 * bdg;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> value(90.0, 210.0), gradient(0.0, 55.0);
  double worst = 0.0;
  for (int n = 0; n < 20000; ++n) {
    const double v = value(rng), g = gradient(rng);
    worst = std::max(worst, std::abs(b.interpolateTable(bt, v, g)[3] - b.evaluate(v, g)[3]));
  }
  INFO("worst table error " << worst << " against the bound " << bound);
  CHECK(worst <= bound);
  CHECK(worst > 0.0);  // the test does sample between points
  // Outside the table's domain nothing is looked up.
  CHECK(b.interpolateTable(bt, 99.0, 30.0)[3] == 0.0);
  CHECK(b.interpolateTable(bt, 150.0, 60.0)[3] == 0.0);
}

TEST_CASE("the empty-space visibility sees every brick a widget can reach, on the 1-D table's axis",
          "[render][widgets][skipping]") {
  // The 1-D function is visible only on (300, 350); one widget lives at 100..150, one beyond 500.
  const TransferFunction tf = TransferFunction::create({{0.0, {0, 0, 0}, 0.0}, {300.0, {1, 1, 1}, 0.0}, {325.0, {1, 1, 1}, 1.0},
                                                        {350.0, {1, 1, 1}, 0.0}, {400.0, {1, 1, 1}, 0.0}})
                                   .value();
  const std::vector<float> table = transferTable(tf, 4096);
  const std::vector<uint32_t> plain = visibilityPrefix(table);
  const TransferWidgets w = widgetsOf({box(100.0, 150.0, 0.0, 10.0, 0.0, 0.0, 1.0), triangle(520.0, 10.0, 0.0, 10.0, 1.0)});
  const std::vector<uint32_t> marked = visibilityPrefix(table, tf, w);
  auto u = [&](double v) { return (v - tf.valueMin()) / (tf.valueMax() - tf.valueMin()); };
  CHECK_FALSE(anyVisible(plain, u(90.0), u(120.0)));
  CHECK(anyVisible(marked, u(90.0), u(120.0)));       // meets the box
  CHECK(anyVisible(marked, u(149.99), u(149.99)));    // a brick of one value inside it
  CHECK_FALSE(anyVisible(marked, u(10.0), u(90.0)));  // left of it, beyond the table spacings
  CHECK_FALSE(anyVisible(marked, u(160.0), u(290.0)));
  CHECK_FALSE(anyVisible(plain, u(600.0), u(700.0)));
  CHECK(anyVisible(marked, u(600.0), u(700.0)));      // beyond the range: clamps to the marked end
  CHECK(anyVisible(marked, u(310.0), u(320.0)));      // the 1-D function's own visibility stays
  // Widgets alone (a TF file without points): the 1-D function is transparent over exactly the
  // widgets' range, so its end entries lie on their supports; widened, values beyond the range
  // (the background, which clamps to an end entry) stay hidden, and the function is unchanged.
  const TransferFunction bare = TransferFunction::create({{w.valueMin(), {0, 0, 0}, 0.0}, {w.valueMax(), {0, 0, 0}, 0.0}}).value();
  const TransferFunction covered = coveringWidgets(bare, w);
  CHECK(covered.valueMin() < w.valueMin());
  CHECK(covered.valueMax() > w.valueMax());
  const std::vector<uint32_t> alone = visibilityPrefix(transferTable(covered, 4096), covered, w);
  auto uc = [&](double v) { return (v - covered.valueMin()) / (covered.valueMax() - covered.valueMin()); };
  CHECK_FALSE(anyVisible(alone, uc(-500.0), uc(50.0)));
  CHECK(anyVisible(alone, uc(-500.0), uc(120.0)));
  CHECK_FALSE(anyVisible(alone, uc(700.0), uc(900.0)));
  // Not widened, a background brick (clamped to the first entry, on the box's support) would show.
  CHECK(anyVisible(visibilityPrefix(transferTable(bare, 4096), bare, w), 0.0, 0.0));
  for (double v : {-1000.0, 0.0, 120.0, 333.0, 2000.0})
    CHECK(evaluateTransferFunction(covered, v) == evaluateTransferFunction(bare, v));
  // A zero-extinction widget adds nothing.
  const TransferWidgets clear = widgetsOf({box(100.0, 150.0, 0.0, 10.0, 0.0, 0.0, 0.0)});
  CHECK(visibilityPrefix(table, tf, clear) == plain);
}

TEST_CASE("widget JSON round-trips and bad widgets are refused with a message naming them", "[render][widgets][json]") {
  const nlohmann::json good = nlohmann::json::parse(R"([
    {"kind": "box", "value": [100, 200], "gradient_per_mm": [10, 50], "value_ramp": 20, "gradient_ramp": 5,
     "rgb": [1, 0.5, 0], "extinction_per_mm": 2},
    {"kind": "triangle", "value": 300, "half_width": 40, "gradient_per_mm": [0, 100], "rgb": [0, 1, 0], "extinction_per_mm": 1}])");
  auto w = TransferWidgets::fromJson(good, "tf");
  REQUIRE(w.ok());
  REQUIRE(w->widgets().size() == 2);
  auto again = TransferWidgets::fromJson(w->toJson(), "tf");
  REQUIRE(again.ok());
  CHECK(again->toJson() == w->toJson());
  CHECK(w->evaluate(300.0, 50.0)[3] == Approx(1.0));

  auto refused = [](const std::string& text, const std::string& fragment) {
    auto r = TransferWidgets::fromJson(nlohmann::json::parse(text), "tf");
    REQUIRE_FALSE(r.ok());
    INFO(r.error().message);
    CHECK(r.error().message.find(fragment) != std::string::npos);
  };
  refused(R"({"kind": "box"})", "must be an array");
  refused(R"([{"kind": "disc", "value": 1}])", "disc");
  refused(R"([{"value": [1, 2]}])", "kind");
  refused(R"([{"kind": "box", "value": [1, 2], "gradient_per_mm": [0, 1], "rgb": [1, 1, 1], "extinction_per_mm": 1, "opacity": 1}])",
          "opacity");
  refused(R"([{"kind": "box", "value": [2, 1], "gradient_per_mm": [0, 1], "rgb": [1, 1, 1], "extinction_per_mm": 1}])",
          "low < high");
  refused(R"([{"kind": "box", "value": [1, 2], "gradient_per_mm": [-1, 1], "rgb": [1, 1, 1], "extinction_per_mm": 1}])",
          "gradient range");
  refused(R"([{"kind": "box", "value": [1, 2], "gradient_per_mm": [0, 1], "value_ramp": 0.6, "rgb": [1, 1, 1], "extinction_per_mm": 1}])",
          "value_ramp");
  refused(R"([{"kind": "box", "value": [1, 2], "gradient_per_mm": [0, 1], "rgb": [1, 1, 2], "extinction_per_mm": 1}])",
          "colour");
  refused(R"([{"kind": "box", "value": [1, 2], "gradient_per_mm": [0, 1], "rgb": [1, 1, 1], "extinction_per_mm": 101}])",
          "extinction");
  refused(R"([{"kind": "box", "value": [1, 2], "gradient_per_mm": [0, 1], "rgb": [1, 1, 1]}])", "extinction_per_mm");
  refused(R"([{"kind": "triangle", "value": 1, "half_width": 0, "gradient_per_mm": [0, 1], "rgb": [1, 1, 1], "extinction_per_mm": 1}])",
          "half_width");
  refused(R"([{"kind": "triangle", "value": 1, "half_width": "wide", "gradient_per_mm": [0, 1], "rgb": [1, 1, 1], "extinction_per_mm": 1}])",
          "widget 0");
  nlohmann::json many = nlohmann::json::array();
  for (int i = 0; i < TransferWidgets::kMaxWidgets + 1; ++i) many.push_back(good[0]);
  auto tooMany = TransferWidgets::fromJson(many, "tf");
  REQUIRE_FALSE(tooMany.ok());
  CHECK(tooMany.error().message.find("at most") != std::string::npos);
}

TEST_CASE("a TF file with widgets alone is a 2-D function transparent in 1-D; relative units refuse widgets",
          "[render][widgets][json]") {
  const Volume v = makeVolume({8, 8, 8}, unitGrid(), [](auto i, auto, auto) { return double(i); });
  auto alone = transferPresetFromJson(nlohmann::json::parse(R"({"units": "physical", "widgets": [
      {"kind": "triangle", "value": 3, "half_width": 1, "gradient_per_mm": [0, 2], "rgb": [1, 1, 1], "extinction_per_mm": 1}]})"),
                                      v, "tf");
  INFO((alone.ok() ? std::string() : alone.error().message));
  REQUIRE(alone.ok());
  CHECK(alone->widgets.widgets().size() == 1);
  CHECK(alone->transferFunction.maxExtinction(-1e9, 1e9) == 0.0);
  CHECK(alone->transferFunction.valueMin() == 2.0);
  CHECK(alone->transferFunction.valueMax() == 4.0);
  auto relative = transferPresetFromJson(nlohmann::json::parse(R"({"units": "vessel", "points": [{"value": 0}, {"value": 1}],
      "widgets": [{"kind": "box", "value": [0, 1], "gradient_per_mm": [0, 2], "rgb": [1, 1, 1], "extinction_per_mm": 1}]})"),
                                         v, "tf");
  REQUIRE_FALSE(relative.ok());
  CHECK(relative.error().message.find("physical units") != std::string::npos);
  auto neither = transferPresetFromJson(nlohmann::json::parse(R"({"units": "physical"})"), v, "tf");
  REQUIRE_FALSE(neither.ok());
  CHECK(neither.error().message.find("widgets") != std::string::npos);
}

TEST_CASE("reference DVR with widgets: a linear field's constant gradient selects or hides a box, the triangle's width follows |g|",
          "[render][reference][widgets]") {
  // value = a x (unit voxels): |gradient| = a everywhere inside (central differences are exact on a
  // linear field away from the clamped faces); a ray along +y at x = 10 sees the constant value 10 a.
  const double a = 4.0;
  const Volume v = makeVolume({20, 20, 10}, unitGrid(), [=](auto i, auto, auto) { return a * double(i); });
  VolumeRenderSettings s = settingsFor(CompositeMode::Dvr, 0.5);
  s.transferFunction = constantTf({0.0, 0.0, 0.0}, 0.0);  // all colour comes from the widgets
  const Vec3 origin(10.0, -10.5, 5.0), dir(0.0, 1.0, 0.0);  // enters at t = 10, leaves at t = 30
  const double tau = 0.05, n = 41.0;                         // 41 samples on t = 10 .. 30
  auto cast = [&](const TransferWidgets& w) {
    s.widgets = w;
    return castOne(v, s, origin, dir);
  };
  const auto shown = cast(widgetsOf({box(30.0, 50.0, 3.0, 5.0, 0.0, 0.0, tau, {0.8, 0.4, 0.2})}));
  const double alpha = 1.0 - std::exp(-tau * n * 0.5);
  CHECK(shown[3] == Approx(alpha).margin(1e-12));
  CHECK(shown[0] == Approx(0.8 * alpha).margin(1e-12));
  // The same box for gradients 5..7: the field's gradient 4 is outside, nothing is shown.
  CHECK(cast(widgetsOf({box(30.0, 50.0, 5.0, 7.0, 0.0, 0.0, tau)}))[3] == 0.0);
  // A triangle centred 1 value unit off: with w(4) = 2 x 4 / 8 = 1 the value 40 is on its edge
  // (zero); with w(4) = 2 it is halfway out (half the extinction).
  CHECK(cast(widgetsOf({triangle(41.0, 2.0, 0.0, 8.0, tau)}))[3] == Approx(0.0).margin(1e-12));
  const auto half = cast(widgetsOf({triangle(41.0, 2.05, 0.0, 4.1, tau)}));  // w(4) = 2
  CHECK(half[3] == Approx(1.0 - std::exp(-0.5 * tau * n * 0.5)).margin(1e-12));
  // Widgets add to the 1-D function's medium.
  s.transferFunction = constantTf({0.0, 0.0, 1.0}, tau);
  const auto sum = cast(widgetsOf({box(30.0, 50.0, 3.0, 5.0, 0.0, 0.0, tau, {1.0, 0.0, 0.0})}));
  const double alpha2 = 1.0 - std::exp(-2.0 * tau * n * 0.5);
  CHECK(sum[3] == Approx(alpha2).margin(1e-12));
  CHECK(sum[0] == Approx(0.5 * alpha2).margin(1e-12));
  CHECK(sum[2] == Approx(0.5 * alpha2).margin(1e-12));
}

TEST_CASE("a triangle widget shows the boundary between two materials without the material whose value lies on it",
          "[render][reference][widgets]") {
  // x < 20: a homogeneous block of value 200 (the material to hide); x >= 20: a step from 0 to
  // 400 across z = 10, blurred over about 2 voxels, so that it passes through 200 with a high
  // gradient (about 100 per mm). Rays along +y: one through the block, one through the step's
  // 200-crossing. A 1-D function cannot show the second without the first.
  const Volume v = makeVolume({40, 20, 20}, unitGrid(), [](auto i, auto, auto k) {
    if (i < 20) return 200.0;
    return 400.0 / (1.0 + std::exp(-(double(k) - 10.0) / 1.0));
  });
  VolumeRenderSettings s = settingsFor(CompositeMode::Dvr, 0.5);
  auto tent = TransferFunction::create({{150.0, {1, 1, 1}, 0.0}, {200.0, {1, 1, 1}, 0.5}, {250.0, {1, 1, 1}, 0.0}});
  REQUIRE(tent.ok());
  s.transferFunction = tent.value();
  const Vec3 dir(0.0, 1.0, 0.0);
  const Vec3 throughBlock(8.0, -5.0, 10.0), throughBoundary(30.0, -5.0, 10.0), farFromBoundary(30.0, -5.0, 17.0);
  // 1-D: both the block and the boundary are opaque.
  CHECK(castOne(v, s, throughBlock, dir)[3] > 0.9);
  CHECK(castOne(v, s, throughBoundary, dir)[3] > 0.9);
  // 2-D: the same tent in value, but only for |g| >= 20 per mm (Levoy: width 50 at |g| = 150).
  s.transferFunction = constantTf({0, 0, 0}, 0.0);
  s.widgets = widgetsOf({triangle(200.0, 50.0, 20.0, 150.0, 0.5, {1, 1, 1})});
  CHECK(castOne(v, s, throughBlock, dir)[3] == 0.0);
  CHECK(castOne(v, s, throughBoundary, dir)[3] > 0.9);
  CHECK(castOne(v, s, farFromBoundary, dir)[3] < 1e-6);  // 400 there, away from the crossing
}
