# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
kinema_add_module(morph
  SOURCES blend_shapes.cpp
  DEPENDS kinema::anim)
