# The mapping engine (ALGORITHM.md §2-§6): fuzzy memberships, subtractive clustering, static
# and dynamic analysis, selection, reflexive fitness, combination of regions. Eigen only.
facemap_library(facemap_fec
  SOURCES src/membership.cpp src/subclust.cpp src/mapping_options.cpp src/region_problem.cpp
          src/mapping_table.cpp
  PUBLIC FaceMap::core NO_PCH)
# No fused multiply-add: results stay bit-identical whatever instruction set a build uses
# (and so no shared precompiled header, whose inline code is compiled without the flag).
# The 4-lane vectors of the kernel pass between inline functions only: their ABI is moot.
target_compile_options(facemap_fec PRIVATE -ffp-contract=off -Wno-psabi)
add_library(FaceMap::fec ALIAS facemap_fec)

# The mapping documents (JSON, CSV): a separate target so the engine stays free of JSON.
facemap_library(facemap_fec_io
  SOURCES src/mapping_table_io.cpp
  PUBLIC FaceMap::fec FaceMap::io)
add_library(FaceMap::fec_io ALIAS facemap_fec_io)
