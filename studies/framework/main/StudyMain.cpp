// main() of every one-study executable: the study's object file registers the
// study (ROVER_STUDY), this runs it with the common command line.
#include "rover/studies/StudyRunner.hpp"

int main(int argc, char** argv) { return rover::study::studyMain(argc, argv); }
