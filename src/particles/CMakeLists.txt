# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
kinema_add_module(particles
  SOURCES frame_io.cpp integrate.cpp noise.cpp scene_json.cpp springs.cpp store.cpp system.cpp
  DEPENDS kinema::anim)
