# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
kinema_add_module(anim
  SOURCES clip.cpp color.cpp easing.cpp path_motion.cpp player.cpp rotation.cpp track.cpp
  DEPENDS kinema::curve)
