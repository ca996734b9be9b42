// Links the generated one-header translation units; building this target is the test.
int main() { return 0; }
