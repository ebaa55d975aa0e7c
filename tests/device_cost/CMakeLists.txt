# The TCG plugin of scripts/device-cost.sh (scripts/device-cost/insn_count.c) counts exactly: a
# program whose instruction count is known (a loop of known length, assembled for the target) runs
# under qemu-user with the plugin for N and 2N iterations, and the counts must be exactly
# 3 N + 4 and 6 N + 4 (difference 3 N). Host builds only, one test per target
# (aarch64, armhf ARM state, armhf Thumb-2) whose cross assembler and qemu-user are installed
# (scripts/install-deps.sh cross); none of them needs the cross build.
if(CMAKE_CROSSCOMPILING)
  return()
endif()
find_program(FOLIO_BASH bash REQUIRED)
# Which targets have their cross assembler/linker and a plugin-capable qemu-user.
set(archs)
foreach(spec "aarch64:aarch64-linux-gnu:qemu-aarch64" "armhf:arm-linux-gnueabihf:qemu-arm"
             "armhf-thumb:arm-linux-gnueabihf:qemu-arm")
  string(REPLACE ":" ";" spec ${spec})
  list(GET spec 0 arch)
  list(GET spec 1 triplet)
  list(GET spec 2 qemu)
  find_program(FOLIO_AS_${triplet} ${triplet}-as)
  find_program(FOLIO_LD_${triplet} ${triplet}-ld)
  # qemu-user's dynamically linked binaries load plugins; the -static ones cannot.
  find_program(FOLIO_QEMU_${qemu} NAMES ${qemu})
  if(FOLIO_AS_${triplet} AND FOLIO_LD_${triplet} AND FOLIO_QEMU_${qemu})
    list(APPEND archs ${arch})
    set(tools_${arch} ${FOLIO_AS_${triplet}} ${FOLIO_LD_${triplet}} ${FOLIO_QEMU_${qemu}})
  else()
    message(STATUS "insn_count_${arch}: no ${triplet}-as/-ld or ${qemu} (scripts/install-deps.sh cross); not registered")
  endif()
endforeach()
if(NOT archs)
  return()
endif()

enable_language(C)
add_library(insn_count MODULE ${PROJECT_SOURCE_DIR}/scripts/device-cost/insn_count.c)
set_target_properties(insn_count PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden)
target_compile_options(insn_count PRIVATE -Wall -Wextra -Werror)

foreach(arch IN LISTS archs)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/work/${arch})
  file(MAKE_DIRECTORY ${work})
  # plugin_count.sh PLUGIN ARCH AS LD QEMU
  add_test(NAME insn_count_${arch}
    COMMAND ${FOLIO_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/plugin_count.sh $<TARGET_FILE:insn_count> ${arch}
            ${tools_${arch}}
    WORKING_DIRECTORY ${work})
  set_tests_properties(insn_count_${arch} PROPERTIES LABELS "unit;device-cost" TIMEOUT 120)
endforeach()
