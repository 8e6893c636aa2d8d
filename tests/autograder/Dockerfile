# The autograder image: the kit's packages (packages.txt, the one list), the kit without
# solutions/, built ahead for the labs it grades, and the unprivileged user "student" the tests
# run as. One image for Gradescope (a custom Docker image; or use the zip of make_zip.sh, whose
# setup.sh does the same on Gradescope's own base) and for PrairieLearn's external grader.
#
#   docker build -f tests/autograder/Dockerfile -t implicit-lab-grader .                 # Debian 12
#   docker build -f tests/autograder/Dockerfile --build-arg BASE=gradescope/autograder-base:ubuntu-22.04 \
#                --build-arg LABS="lab01 lab05" -t implicit-lab-grader .
#
# Built from the kit's root. Only what grading needs is copied: never solutions/.
ARG BASE=debian:12
FROM ${BASE}
ARG LABS=""
ENV DEBIAN_FRONTEND=noninteractive LABKIT_KIT=/opt/implicit-lab
COPY packages.txt /opt/implicit-lab/packages.txt
RUN apt-get update \
 && apt-get install -y --no-install-recommends ca-certificates python3 binutils util-linux \
      $(sed 's/#.*//; s/[[:space:]]//g; /^$/d' /opt/implicit-lab/packages.txt) \
 && rm -rf /var/lib/apt/lists/* \
 && (id student > /dev/null 2>&1 || useradd --no-create-home --shell /usr/sbin/nologin student)
COPY CMakeLists.txt CMakePresets.json labkit README.student.md /opt/implicit-lab/
COPY cmake /opt/implicit-lab/cmake
COPY src /opt/implicit-lab/src
COPY labs /opt/implicit-lab/labs
COPY tests /opt/implicit-lab/tests
RUN rm -rf /opt/implicit-lab/tests/bench \
 && python3 /opt/implicit-lab/tests/grading/grade.py --build-only \
      --build-dir /opt/implicit-lab/build/student --work /opt/implicit-lab/build/grade ${LABS} \
 && echo "${LABS}" > /opt/implicit-lab/autograder_labs \
 && chmod -R a+rX /opt/implicit-lab
# PrairieLearn: set "entrypoint" to this (tests/prairielearn/info.json.example).
CMD ["/opt/implicit-lab/tests/prairielearn/run.sh"]
