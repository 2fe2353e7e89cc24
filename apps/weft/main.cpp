// weft command line: parses arguments, calls into lib/, maps errors to exit codes.
int main() { return 0; }
