hairmesh_add_plugin(hairmesh_povray povray povray.cpp)
