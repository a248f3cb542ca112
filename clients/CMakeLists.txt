# curbside::client — client library, replay, planner, load generator, visualiser (issue 7).
