lfc_test(test_model SOURCES test_model.cpp LIBS lfc::model)
