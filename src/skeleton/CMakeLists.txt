# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
kinema_add_module(skeleton
  SOURCES clip_binding.cpp gltf_character.cpp pose.cpp skeleton.cpp skin.cpp
  DEPENDS kinema::anim)
