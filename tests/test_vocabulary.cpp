// The shared vocabulary (vocabulary.hpp): one name per value, parsed back to the same value,
// errors that name the field and list the choices.
#include <gtest/gtest.h>

#include <set>

#include "restitution/errors.hpp"
#include "restitution/vocabulary.hpp"

using namespace restitution;

namespace {
template <class E>
void round_trips() {
  std::set<std::string> seen;
  for (const auto& [value, name] : EnumNames<E>::table) {
    EXPECT_TRUE(seen.insert(name).second) << "duplicate name " << name;
    EXPECT_STREQ(to_string(value), name);
    EXPECT_EQ(from_string<E>(name, "field"), value) << name;
  }
  EXPECT_EQ(enum_names<E>().size(), EnumNames<E>::table.size());
}
}  // namespace

TEST(Vocabulary, EveryNameRoundTrips) {
  round_trips<StopReason>();
  round_trips<WallKind>();
  round_trips<Integrator>();
  round_trips<ImpactRule>();
  round_trips<SpectrumSolver>();
  round_trips<Precision>();
  round_trips<HardWallEngine>();
  round_trips<SoftModel>();
  round_trips<BondKind>();
}

TEST(Vocabulary, UnknownNameNamesTheFieldAndTheChoices) {
  try {
    from_string<WallKind>("glass", "--wall");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--wall");
    EXPECT_STREQ(e.what(), "--wall: must be one of hard, soft, well; got 'glass'");
  }
}

// Only a proof (or a run that was asked to last a given time) is a final answer.
TEST(Vocabulary, FinalStopReasons) {
  EXPECT_TRUE(is_final(StopReason::receded));
  EXPECT_TRUE(is_final(StopReason::duration));
  EXPECT_TRUE(is_final(StopReason::half_period));
  EXPECT_FALSE(is_final(StopReason::max_impacts));
  EXPECT_FALSE(is_final(StopReason::horizon));
}
