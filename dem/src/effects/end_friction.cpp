// End friction: the platens restrain the specimen's ends (Coulomb friction, glued or bilateral
// interfaces, deformable steel platens). It lives in the platens' own keys (dem/platens.hpp); it is
// listed here so the catalogue names every effect the model can switch on.
#include "dem/effects.hpp"

namespace dem {

namespace {
class EndFriction : public Effect {
public:
  std::string name() const override { return "end_friction"; }
  std::vector<EffectKey> keys() const override { return {}; }
  std::string other_keys() const override {
    return "platens.friction (Coulomb mu), platens.interface (sliding | glued | bilateral), platens.type (rigid | fem)";
  }
  std::string models() const override { return "restraint of the specimen ends by the platens (friction, glue, steel platens)"; }
  std::string signature() const override {
    return "a higher unconfined strength (109 -> 129 MPa at mu 0.3), apparent E and nu changed by end-zone damage; "
           "steel platens lower the ram E by their series compliance (88 -> 68 GPa), the gauge E unchanged";
  }
  std::string test() const override {
    return "tests/test_laboratory.cpp, tests/test_fem_platen.cpp; verification/boundary_conditions/bc_study.py";
  }
  bool active(const EffectSettings&) const override { return false; }  // acts through the platens' keys
};
}  // namespace

std::unique_ptr<Effect> make_end_friction() { return std::make_unique<EndFriction>(); }

}  // namespace dem
