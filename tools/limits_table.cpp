// pgmorl_limits_table: prints the table of shared limits (pgmorl/limits.h) as the Markdown rows
// that docs/NODES.md carries between its "limits table" markers.
#include <iostream>

#include "pgmorl/limits.h"

int main()
{
  std::cout << pgmorl::limitsMarkdown();
  return 0;
}
