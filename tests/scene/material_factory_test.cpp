// makeMaterial: pbrt-v3 types, defaults, parameter aliases and warnings.
#include <gtest/gtest.h>

#include "support/params.h"
#include "viscache/scene/material_factory.h"
#include "viscache/util/log.h"

namespace viscache {
namespace {

using test::numberParam;
using test::stringParam;


const Vec3 kUp(0, 0, 1);

TEST(MaterialFactory, TypesAndNone) {
    for (const char* type : {"matte", "plastic", "substrate", "metal", "mirror", "glass", "uber"}) {
        auto m = makeMaterial(type, ParamSet{}, {}, LoadContext{});
        ASSERT_TRUE(m) << type;
        EXPECT_EQ(m->typeName(), type);
    }
    EXPECT_FALSE(makeMaterial("", ParamSet{}, {}, LoadContext{}));
    EXPECT_FALSE(makeMaterial("none", ParamSet{}, {}, LoadContext{}));
}

TEST(MaterialFactory, DefaultIsGreyMatte) {
    auto m = makeDefaultMaterial();
    ASSERT_TRUE(m);
    EXPECT_EQ(m->typeName(), "matte");
    EXPECT_NEAR(m->eval(Vec2(), kUp, kUp).r, 0.5f * kInvPi, 1e-6f);
}

TEST(MaterialFactory, MatteKdFromParameter) {
    ParamSet ps;
    ps.add(numberParam("rgb", "Kd", {0.1, 0.2, 0.3}));
    auto m = makeMaterial("matte", ps, {}, LoadContext{});
    Color f = m->eval(Vec2(), kUp, kUp);
    EXPECT_NEAR(f.b, 0.3f * kInvPi, 1e-6f);
    EXPECT_TRUE(m->hasSmoothLobes());
    EXPECT_FALSE(m->isTransmissive());
}

TEST(MaterialFactory, UnknownTypeWarnsAndGivesGreyMatte) {
    LoadContext ctx;
    ctx.location = SourceLocation{"s.pbrt", 4, 1};
    ParamSet ps;
    ps.add(numberParam("float", "whatever", {1}));
    int before = warningCount();
    auto m = makeMaterial("disney", ps, {}, ctx);
    EXPECT_EQ(warningCount(), before + 1);
    ASSERT_TRUE(m);
    EXPECT_EQ(m->typeName(), "matte");
    EXPECT_NEAR(m->eval(Vec2(), kUp, kUp).g, 0.5f * kInvPi, 1e-6f);
}

TEST(MaterialFactory, GlassIndexAliasAndRoughness) {
    ParamSet smooth;
    smooth.add(numberParam("float", "index", {1.33}));
    auto g = makeMaterial("glass", smooth, {}, LoadContext{});
    EXPECT_TRUE(g->isTransmissive());
    EXPECT_FALSE(g->hasSmoothLobes());
    auto t = g->sample(Vec2(), kUp, 0.99f, Vec2());  // normal incidence: F = 2%, refract
    ASSERT_TRUE(t);
    EXPECT_NEAR(t->eta, 1.33f, 1e-6f);
    ParamSet r2;
    r2.add(numberParam("float", "uroughness", {0.1}));
    r2.add(numberParam("float", "vroughness", {0.1}));
    EXPECT_TRUE(makeMaterial("glass", r2, {}, LoadContext{})->hasSmoothLobes());
}

TEST(MaterialFactory, MetalSmoothWithoutRemapIsStillGlossy) {
    // pbrt-v3 metal's default roughness 0.01, not remapped, is alpha 0.01: glossy, not a delta.
    ParamSet ps;
    Param remap;
    remap.type = "bool";
    remap.name = "remaproughness";
    remap.bools = {false};
    ps.add(remap);
    EXPECT_TRUE(makeMaterial("metal", ps, {}, LoadContext{})->hasSmoothLobes());
    ParamSet zero;
    zero.add(remap);
    zero.add(numberParam("float", "roughness", {0}));
    EXPECT_FALSE(makeMaterial("metal", zero, {}, LoadContext{})->hasSmoothLobes());
}

TEST(MaterialFactory, UberOpacityMakesItTransmissive) {
    ParamSet ps;
    ps.add(numberParam("rgb", "Kd", {1, 1, 1}));
    ps.add(numberParam("rgb", "Ks", {0, 0, 0}));
    ps.add(numberParam("rgb", "opacity", {0.531049, 0.531049, 0.531049}));
    auto m = makeMaterial("uber", ps, {}, LoadContext{});
    EXPECT_TRUE(m->isTransmissive());
    EXPECT_FALSE(makeMaterial("uber", ParamSet{}, {}, LoadContext{})->isTransmissive());
}

TEST(MaterialFactory, BumpmapWarnsOnceAndIsMarkedUsed) {
    NamedTextures named;
    ParamSet ps;
    ps.add(stringParam("texture", "bumpmap", "bump"));
    int before = warningCount();
    makeMaterial("matte", ps, named, LoadContext{});
    makeMaterial("matte", ps, named, LoadContext{});
    EXPECT_LE(warningCount(), before + 1);  // once per process (an earlier test may have warned)
    EXPECT_TRUE(ps.find("bumpmap")->used);
}

TEST(MaterialFactory, MixBlendsNamedMaterials) {
    NamedMaterials materials;
    ParamSet white;
    white.add(numberParam("rgb", "Kd", {1, 1, 1}));
    materials["white"] = makeMaterial("matte", white, {}, LoadContext{});
    ParamSet black;
    black.add(numberParam("rgb", "Kd", {0, 0, 0}));
    materials["black"] = makeMaterial("matte", black, {}, LoadContext{});
    ParamSet mix;
    mix.add(stringParam("string", "namedmaterial1", "white"));
    mix.add(stringParam("string", "namedmaterial2", "black"));
    mix.add(numberParam("rgb", "amount", {0.25, 0.25, 0.25}));
    auto m = makeMaterial("mix", mix, {}, LoadContext{}, &materials);
    ASSERT_TRUE(m);
    EXPECT_NEAR(m->eval(Vec2(), kUp, kUp).r, 0.25f * kInvPi, 1e-6f);
    auto s = m->sample(Vec2(), kUp, 0.1f, Vec2(0.3f, 0.3f));
    ASSERT_TRUE(s);
    EXPECT_NEAR(s->f.r, m->eval(Vec2(), kUp, s->wi).r, 1e-6f);
    EXPECT_NEAR(s->pdf, m->pdf(Vec2(), kUp, s->wi), 1e-6f);

    int before = warningCount();
    auto fallback = makeMaterial("mix", mix, {}, LoadContext{});  // no named materials given
    EXPECT_EQ(warningCount(), before + 1);
    ASSERT_TRUE(fallback);
}

}  // namespace
}  // namespace viscache
