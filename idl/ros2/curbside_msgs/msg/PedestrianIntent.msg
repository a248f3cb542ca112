# Matches curbside_msgs::msg::dds_::PedestrianIntent_ (idl/curbside_ros2.idl).
uint32 track_id
float32 p_raw
float32 p_cal
float32 confidence
uint8 DECISION_NO_CROSS=0
uint8 DECISION_CROSS=1
uint8 DECISION_ABSTAIN=2
uint8 decision
uint8 REASON_CONFIDENT=0
uint8 REASON_OUT_OF_DISTRIBUTION=1
uint8 reason
float32 kl_score
float32 d2
float32 d2_class
float32[16] attention
