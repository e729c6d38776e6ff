# studies: the study framework (framework/) and the predefined study executables.
