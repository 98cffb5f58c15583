// The pipeline's operator actions (core): isolations restored from the start, cleared, and a
// strategy replaced under running isolations.
#include <catch2/catch.hpp>

#include <vector>

#include "fdi/runtime/pipeline.hpp"
#include "fdi/config/group_config.hpp"

using namespace fdi;

namespace {
GroupModel five_main() { return config::load_group(std::string(FDI_SOURCE_DIR) + "/configs/groups/five_main.yaml"); }

/// A strategy that counts its resets.
class Counting final : public IsolationStrategy {
 public:
  explicit Counting(int* resets) : resets_(resets) {}
  bool evaluate(const IsolationEpoch&, IsolationOutput&, std::string&) override { return true; }
  void reset() override { ++*resets_; }
  const std::string& name() const override { return name_; }

 private:
  int* resets_;
  std::string name_ = "counting";
};

/// Steps the pipeline with every main reading value v (a consistent set: H w with w = 0 -> 0).
const PipelineOutput& step(FdiPipeline& p, long k) {
  std::vector<double> zero(8, 0.0);
  return p.step(k, zero.data(), zero.data());
}
}  // namespace

TEST_CASE("a restored isolation is out of the estimate from the first epoch and reported", "[pipeline][restore]") {
  FdiPipeline p(five_main(), nullptr);
  CHECK(p.restore_isolation(3));
  CHECK_FALSE(p.restore_isolation(3));  // already
  CHECK_FALSE(p.restore_isolation(5));  // not a main
  CHECK_FALSE(p.restore_isolation(-1));
  long k = 0;
  while (!step(p, k).ready) ++k;
  CHECK(p.output().isolated == std::vector<int>{3});
  CHECK(p.output().used_mask == 0x17);
  CHECK(p.output().usable_mains == 4);
}

TEST_CASE("clearing releases the channel, restarts its filter and resets the strategy", "[pipeline][restore]") {
  int resets = 0;
  FdiPipeline p(five_main(), std::make_unique<Counting>(&resets));
  REQUIRE(p.restore_isolation(1));
  REQUIRE(p.restore_isolation(4));
  long k = 0;
  for (; k < 20; ++k) step(p, k);
  REQUIRE(p.output().used_mask == 0x0D);
  const int before = resets;
  CHECK(p.clear_isolation(2) == 0);  // not isolated: nothing
  CHECK(resets == before);
  CHECK(p.clear_isolation(4) == 1);
  CHECK(resets == before + 1);
  CHECK(p.output().isolated == std::vector<int>{1});
  step(p, k++);
  CHECK_FALSE(p.filter_warm(4));          // restarted
  CHECK(p.output().used_mask == 0x0D);    // not yet back
  for (int i = 0; i < 10; ++i) step(p, k++);
  CHECK(p.output().used_mask == 0x1D);    // back once warm
  CHECK(p.clear_isolation(-1) == 1);
  for (int i = 0; i < 10; ++i) step(p, k++);
  CHECK(p.output().used_mask == 0x1F);
  CHECK(p.output().isolated.empty());
}

TEST_CASE("a replaced strategy takes over with the isolations kept", "[pipeline][restore]") {
  int a = 0, b = 0;
  FdiPipeline p(five_main(), std::make_unique<Counting>(&a));
  REQUIRE(p.restore_isolation(0));
  p.replace_strategy(std::make_unique<Counting>(&b));
  long k = 0;
  for (; k < 20; ++k) step(p, k);
  CHECK(p.output().isolated == std::vector<int>{0});
  CHECK(p.output().used_mask == 0x1E);
  CHECK_FALSE(p.output().strategy_disabled);
}
