# One library per job, all from Debian 12's packages (see packaging/setup-debian.sh).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED CONFIG)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED CONFIG)
find_package(assimp REQUIRED CONFIG)
find_package(TBB REQUIRED CONFIG)
find_package(Threads REQUIRED)
# QtCore is the plugin mechanism (QPluginLoader); the GUI modules need the rest.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core)

if(FACEMAP_BUILD_GUI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Gui Widgets OpenGL OpenGLWidgets PrintSupport Test
               SerialPort Svg)
  find_package(QCustomPlotQt6 REQUIRED CONFIG)
  # Debian's VTK references MPI::MPI_C from VTK::mpi; an empty stand-in keeps it out.
  if(NOT TARGET MPI::MPI_C)
    add_library(MPI::MPI_C INTERFACE IMPORTED)
  endif()
  # Never GUISupportQt / RenderingQt / ViewsQt: those are Debian's Qt 5 builds.
  find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel CommonColor
               FiltersCore FiltersSources FiltersGeneral RenderingCore RenderingOpenGL2
               RenderingUI RenderingFreeType RenderingAnnotation InteractionStyle IOImage)
  find_package(OpenGL REQUIRED COMPONENTS EGL OpenGL)
endif()

if(FACEMAP_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(FACEMAP_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
