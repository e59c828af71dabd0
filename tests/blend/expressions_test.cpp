#include "facecap/blend/expressions.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace facecap::blend {
namespace {

TEST(Expressions, BaseFacesAreTheContractsElevenInOrder) {
  const char* expected[] = {"neutral",         "nose_wrinkle", "brow_knit",          "eyes_wide",
                            "brow_raise",      "mouth_open_wide", "eyes_close",      "cheek_raise",
                            "upper_lip_raise", "lower_lip_depress", "mouth_corner_depress", "mouth_stretch"};
  const auto faces = base_faces();
  ASSERT_EQ(faces.size(), 12u);
  for (std::size_t i = 0; i < faces.size(); ++i) EXPECT_EQ(faces[i].name, expected[i]);
  EXPECT_EQ(faces[0].kind, TargetKind::neutral);
  EXPECT_EQ(find_expression("brow_raise")->facs, "AU1+2");
  EXPECT_EQ(find_expression("nose_wrinkle")->prompt_ja, "鼻に皺を寄せる");
}

TEST(Expressions, VisemeSetsHaveUniqueNames) {
  EXPECT_EQ(visemes().size(), 15u);
  EXPECT_EQ(visemes()[0].name, "viseme_sil");
  EXPECT_EQ(japanese_visemes().size(), 6u);
  std::set<std::string> names;
  for (auto set : {base_faces(), visemes(), japanese_visemes()})
    for (const auto& e : set) EXPECT_TRUE(names.insert(std::string(e.name)).second) << e.name;
  EXPECT_FALSE(find_expression("smile"));
}

}  // namespace
}  // namespace facecap::blend
