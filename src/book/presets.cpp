// Paper stocks and cover defaults: the physical values a book file starts from.
#include "book/book_file.h"

namespace folio::book {

bool paperPreset(std::string_view name, PaperSpec& out) {
  struct Preset {
    std::string_view name;
    double grammage_gsm, bending_stiffness_mNm, thickness_um, opacity;
  };
  // "seed" is the seed paper's dimensionless model: the simulation keys on the name, and the
  // physical values below only set mass and look (they match copy paper). Opacities are typical
  // of the stocks: 70 g/m^2 uncoated book paper 0.90, 80 g/m^2 copy paper 0.93, coated art 0.97.
  static constexpr Preset kPresets[] = {
      {"copy", 80.0, 0.33, 100.0, 0.93},
      {"book", 70.0, 0.20, 95.0, 0.90},
      {"art", 130.0, 0.70, 110.0, 0.97},
      {"seed", 80.0, 0.33, 100.0, 0.93},
  };
  for (const Preset& p : kPresets) {
    if (p.name == name) {
      out = PaperSpec{std::string(p.name), p.grammage_gsm, p.bending_stiffness_mNm, p.thickness_um,
                      p.opacity};
      return true;
    }
  }
  return false;
}

CoverSpec coverDefaults(CoverType type) {
  switch (type) {
    case CoverType::Soft:
      return {CoverType::Soft, 0.3, 250.0, 8.0};
    case CoverType::Hard:
      return {CoverType::Hard, 2.0, 1200.0, 2000.0};
    case CoverType::None:
      break;
  }
  return {};
}

}  // namespace folio::book
