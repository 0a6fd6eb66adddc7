# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
kinema_add_module(skeleton
  SOURCES clip_binding.cpp gltf_character.cpp ik.cpp ik_aim.cpp ik_ccd_wang1991.cpp ik_chain_file.cpp ik_dls_wampler1986.cpp ik_fabrik_aristidou2011.cpp ik_jacobian.cpp
          ik_jacobian_transpose_wolovich1984.cpp ik_recipes.cpp ik_sdls_buss2005.cpp ik_solvers.cpp ik_two_bone.cpp joint_limit.cpp pose.cpp
          skeleton.cpp skin.cpp
  DEPENDS kinema::anim)
