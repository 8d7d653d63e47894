// The version and the instruction set the library was built for (version.hpp).
#include <gtest/gtest.h>

#include <string>

#include "restitution/version.hpp"

TEST(Version, NamesTheInstructionSet) {
  EXPECT_FALSE(std::string(restitution::version).empty());
  const std::string isa = restitution::instruction_set();
  EXPECT_EQ(isa.rfind("x86-64", 0), 0u) << isa;
#if defined(__FMA__)
  EXPECT_NE(isa.find("fma"), std::string::npos) << isa;  // tests and library share the flags
#endif
}
