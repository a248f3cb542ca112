# deploy/ holds DDS XML profiles and deployment files; nothing to compile.
