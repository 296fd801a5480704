# Precompiled headers. Eigen, nlohmann::json and GoogleTest are parsed and instantiated once per
# build instead of once per source file: a cold build (CI) is about a fifth faster. A precompiled
# header only serves compilations with the same flags, so there are two, each owned by a target
# that nothing links: one for the shared libraries and plugins (-fPIC) and one for the
# GoogleTest programs (compiled -fPIC too, as those linking Qt are anyway).
# ccache reuses a compilation only while the precompiled header is not rebuilt, so a build
# folder next to many others sharing one cache may prefer -DFACEMAP_PCH=OFF.
option(FACEMAP_PCH "Precompile Eigen, nlohmann::json and GoogleTest" OFF)

set(FACEMAP_PCH_HEADER ${CMAKE_CURRENT_LIST_DIR}/pch/engine.hpp)
if(FACEMAP_PCH)
  add_library(facemap_pch_engine OBJECT ${CMAKE_CURRENT_LIST_DIR}/pch/anchor.cpp)
  # facemap_warnings too: -Wpedantic changes predefined macros (__cpp_runtime_arrays).
  target_link_libraries(facemap_pch_engine PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json
                                                   facemap_warnings)
  target_precompile_headers(facemap_pch_engine PRIVATE ${FACEMAP_PCH_HEADER})
  if(FACEMAP_BUILD_TESTS)
    add_library(facemap_pch_test OBJECT ${CMAKE_CURRENT_LIST_DIR}/pch/anchor.cpp)
    target_link_libraries(facemap_pch_test PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json
                                                   GTest::gtest facemap_warnings)
    target_compile_options(facemap_pch_test PRIVATE -fPIC)
    target_precompile_headers(facemap_pch_test PRIVATE ${FACEMAP_PCH_HEADER}
                              <gtest/gtest.h>)
  endif()
endif()

# facemap_use_pch(target engine|test): compile `target` with that precompiled header.
function(facemap_use_pch target kind)
  if(FACEMAP_PCH)
    target_precompile_headers(${target} REUSE_FROM facemap_pch_${kind})
  endif()
endfunction()
