// The one source of the targets that own a precompiled header (cmake/FaceMapPch.cmake).
