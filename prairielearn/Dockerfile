# The grading image for PrairieLearn's external grader, on Debian bookworm. Its steps are the
# install that is tested on a bare bookworm machine (prairielearn/README.md): the grader's
# .deb, made by scripts/package, installed with apt, which brings Mesa's llvmpipe, and the
# entrypoint. Build it from the repository's top folder, after scripts/package:
#   docker build -f prairielearn/Dockerfile -t my-course/shader-grader .
FROM debian:bookworm-slim
COPY build-deb/shader-grader_*.deb /tmp/
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends /tmp/shader-grader_*.deb \
 && rm -rf /var/lib/apt/lists/* /tmp/shader-grader_*.deb
COPY prairielearn/run.sh /grader/run.sh
RUN chmod +x /grader/run.sh
