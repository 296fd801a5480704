facemap_test(test_io_documents SOURCES test_documents.cpp LIBRARIES FaceMap::io)
