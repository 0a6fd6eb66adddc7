# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
kinema_add_module(morph
  SOURCES blend_shapes.cpp live_link.cpp markers.cpp solve.cpp
  DEPENDS kinema::anim)
