# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
kinema_add_module(curve
  SOURCES bernstein_roots.cpp bezier.cpp bspline.cpp catmull_rom.cpp linear.cpp polynomial.cpp spline.cpp
  DEPENDS kinema::core)
