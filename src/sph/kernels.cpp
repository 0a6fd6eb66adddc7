// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include "kinema/sph/kernels.h"

namespace kinema::sph {

std::string_view to_string(KernelKind kind) noexcept {
  switch (kind) {
    case KernelKind::CubicSpline: return "cubic";
    case KernelKind::WendlandQuinticC2: return "wendland";
    case KernelKind::Mueller2003: return "mueller2003";
  }
  return "cubic";
}

bool kernel_from_string(std::string_view name, KernelKind& kind) noexcept {
  if (name == "cubic") {
    kind = KernelKind::CubicSpline;
  } else if (name == "wendland") {
    kind = KernelKind::WendlandQuinticC2;
  } else if (name == "mueller2003" || name == "poly6") {
    kind = KernelKind::Mueller2003;
  } else {
    return false;
  }
  return true;
}

}  // namespace kinema::sph
