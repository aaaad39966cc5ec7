# ClearPath backend tests
