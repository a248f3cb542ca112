# curbside::service — curbsided, the Fast DDS inference service (issue 6).
