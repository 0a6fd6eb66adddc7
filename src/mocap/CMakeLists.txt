# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
kinema_add_module(mocap
  SOURCES bvh_motion.cpp bvh_reader.cpp bvh_writer.cpp stick_figure.cpp
  DEPENDS kinema::skeleton)
