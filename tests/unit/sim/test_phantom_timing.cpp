// Hidden by default ([.]): prints generation times of the seed-sized phantoms.
// Run with: test_sim "[timing]"
#include "sim_test_helpers.h"

using namespace af;
using namespace af::sim;

TEST_CASE("seed-sized phantom generation time", "[.][timing]") {
  for (int threads : {1, 2}) {
    for (PhantomKind kind : {PhantomKind::Angio, PhantomKind::Ct, PhantomKind::Mr}) {
      PhantomOptions o;
      o.kind = kind;
      o.threads = threads;
      const Phantom ph = test::makePhantom(o);
      const Dims3 d = ph.volume.dims();
      WARN(phantomKindName(kind) << " " << d.x << "x" << d.y << "x" << d.z << " threads " << ph.threadsUsed
                                 << ": " << ph.generationSeconds << " s");
    }
  }
}
