# The compose swarm on a real Docker daemon (label `docker`): tests/docker/compose_swarm_test.sh.
# docker_images builds the base images (mmdebstrap, no registry) and dds-swarm:latest or
# reuses them; the compose tests need it (fixture). Each test skips (77, loudly) only when no
# Docker daemon answers; tools/test.sh --docker starts one. RUN_SERIAL: a lockstep swarm of
# containers beside other multi-process tests on 2 cores would starve its liveliness.
find_program(SWARM_BASH bash REQUIRED)
set(_compose_test ${CMAKE_CURRENT_SOURCE_DIR}/compose_swarm_test.sh)

add_test(NAME docker_images
  COMMAND ${SWARM_BASH} ${_compose_test} images ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/images)
set_tests_properties(docker_images PROPERTIES
  LABELS docker TIMEOUT 1800 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
  FIXTURES_SETUP dds_swarm_image)

foreach(mode fig5 fault stop)
  add_test(NAME docker_compose_${mode}
    COMMAND ${SWARM_BASH} ${_compose_test} ${mode} $<TARGET_FILE:swarm>
            ${CMAKE_CURRENT_BINARY_DIR}/${mode} ${PROJECT_SOURCE_DIR})
  math(EXPR _compose_domain "${SWARM_TEST_DOMAIN_BASE} + 19")  # offset table: tests/integration
  set_tests_properties(docker_compose_${mode} PROPERTIES
    LABELS docker TIMEOUT 900 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
    ENVIRONMENT SWARM_TEST_COMPOSE_DOMAIN=${_compose_domain}
    FIXTURES_REQUIRED dds_swarm_image)
endforeach()

# The container hardening of the generated compose file on a real daemon: docker inspect
# (CapDrop ALL, no-new-privileges, ReadonlyRootfs, tmpfs /tmp, /out the only writable mount),
# the processes' capabilities and NoNewPrivs inside the running containers, and paper_fig5
# still equal to the in-process run.
add_test(NAME docker_hardening
  COMMAND ${SWARM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/hardening_test.sh $<TARGET_FILE:swarm>
          ${CMAKE_CURRENT_BINARY_DIR}/hardening ${PROJECT_SOURCE_DIR})
set_tests_properties(docker_hardening PROPERTIES
  LABELS docker TIMEOUT 900 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
  FIXTURES_REQUIRED dds_swarm_image)

# Docker Swarm mode (`swarm compose --stack`, tests/docker/stack_test.sh): a one-node swarm
# made by the fixture docker_swarm_up (`docker swarm init --advertise-addr 127.0.0.1`, unless
# the daemon is already in a swarm) and left by docker_swarm_down only if it was made there.
set(_stack_test ${CMAKE_CURRENT_SOURCE_DIR}/stack_test.sh)
add_test(NAME docker_swarm_up COMMAND ${SWARM_BASH} ${_stack_test} up ${CMAKE_CURRENT_BINARY_DIR}/swarm_node)
add_test(NAME docker_swarm_down COMMAND ${SWARM_BASH} ${_stack_test} down ${CMAKE_CURRENT_BINARY_DIR}/swarm_node)
set_tests_properties(docker_swarm_up PROPERTIES
  LABELS docker TIMEOUT 180 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE FIXTURES_SETUP dds_swarm_node)
set_tests_properties(docker_swarm_down PROPERTIES
  LABELS docker TIMEOUT 180 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE FIXTURES_CLEANUP dds_swarm_node)
foreach(mode fig5 rejoin names)
  add_test(NAME docker_stack_${mode}
    COMMAND ${SWARM_BASH} ${_stack_test} ${mode} $<TARGET_FILE:swarm>
            ${CMAKE_CURRENT_BINARY_DIR}/stack_${mode} ${PROJECT_SOURCE_DIR})
  math(EXPR _stack_domain "${SWARM_TEST_DOMAIN_BASE} + 19")  # offset table: tests/integration
  set_tests_properties(docker_stack_${mode} PROPERTIES
    LABELS docker TIMEOUT 900 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
    ENVIRONMENT SWARM_TEST_COMPOSE_DOMAIN=${_stack_domain}
    FIXTURES_REQUIRED "dds_swarm_image;dds_swarm_node")
endforeach()
