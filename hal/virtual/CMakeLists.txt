# filled by the virtual backend
