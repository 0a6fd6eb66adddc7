# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
kinema_add_module(anim
  SOURCES clip.cpp clip_json.cpp color.cpp easing.cpp gltf.cpp path_motion.cpp player.cpp rotation.cpp tinygltf.cpp
          track.cpp
  DEPENDS kinema::curve)
