# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
kinema_add_module(mocap
  SOURCES bone_map.cpp bvh_motion.cpp cleanup.cpp bvh_reader.cpp bvh_writer.cpp retarget.cpp retarget_motion.cpp stick_figure.cpp walk.cpp
  DEPENDS kinema::skeleton)
