# cloud-filter: RGB-D frame -> filtered cloud with colours and normals (report 3.1).
find_package(PCL 1.13 REQUIRED COMPONENTS common io filters search kdtree surface features)

add_library(rgbd_cloud_filter src/cloud_filter.cpp)
target_include_directories(rgbd_cloud_filter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${PCL_INCLUDE_DIRS})
target_compile_definitions(rgbd_cloud_filter PUBLIC ${PCL_DEFINITIONS})
target_link_libraries(rgbd_cloud_filter PUBLIC rgbd_cloud_codec ${PCL_LIBRARIES})

add_executable(cloud-filter src/main.cpp)
target_link_libraries(cloud-filter PRIVATE rgbd_cloud_filter rgbd_node)
