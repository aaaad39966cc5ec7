# filled by the clearpath backend
