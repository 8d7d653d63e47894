// The result schema (schema.hpp): names unique and spelled as identifiers, units from
// conventions.md, one line of doc each; every option the CLI and Python describe is described.
#include <gtest/gtest.h>

#include <cctype>
#include <set>
#include <stdexcept>
#include <string>

#include "restitution/schema.hpp"

using namespace restitution;

namespace {
// (s: seconds of the wall clock, for options about the run itself.)
// (The MD bonds' parameters have units of their own: alpha m/(t0^2 a), toda b 1/a, ...)
const std::set<std::string> units = {
    "",           "t0",           "a",        "m",          "a/t0",
    "1/t0",       "m/t0^2",       "m a/t0",   "m a^2/t0^2", "s",
    "m/(t0^2 a)", "m/(t0^2 a^2)", "m a/t0^2", "1/a",        "m/(t0^2 a^(1/2))"};

template <class R>
void well_formed() {
  std::set<std::string> names;
  for (const Field<R>& f : fields<R>()) {
    const std::string name = f.name;
    EXPECT_TRUE(names.insert(name).second) << "duplicate " << name;
    for (char c : name) EXPECT_TRUE(std::islower(c) || std::isdigit(c) || c == '_') << name;
    EXPECT_TRUE(units.count(f.unit)) << name << ": unit '" << f.unit << "'";
    const std::string doc = f.doc;
    EXPECT_FALSE(doc.empty()) << name;
    EXPECT_EQ(doc.find('\n'), std::string::npos) << name;
  }
  EXPECT_TRUE(names.count("eta")) << "every result reports eta";
}
}  // namespace

TEST(Schema, FieldsAreWellFormed) {
  well_formed<HardWallResult>();
  well_formed<SoftWallResult>();
  well_formed<WellResult>();
  well_formed<MdResult>();
}

TEST(Schema, OptionsAreDescribedOnce) {
  for (OptionGroup g : {OptionGroup::chain, OptionGroup::hard, OptionGroup::soft, OptionGroup::md,
                        OptionGroup::spectrum, OptionGroup::collide}) {
    std::set<std::string> names;
    for (const OptionDoc& d : option_docs(g)) {
      EXPECT_TRUE(names.insert(d.name).second) << d.name;
      EXPECT_TRUE(units.count(d.unit)) << d.name;
      EXPECT_FALSE(option_help(g, d.name).empty());
    }
  }
  EXPECT_EQ(option_help(OptionGroup::hard, "velocity"),
            "Approach speed v_c; eta does not depend on it (a/t0)");
  EXPECT_THROW(option_help(OptionGroup::hard, "no-such-option"), std::logic_error);
}
